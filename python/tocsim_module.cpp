// The Python module tocsim._tocsim: the C++ API of include/tocsim/tocsim.h with numpy arrays.
// The package tocsim (python/tocsim/__init__.py) re-exports it and adds the pure-Python parts.
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "tocsim/tocsim.h"

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style>;

// the trace as {column: array of shape (samples, n_robots)}
py::dict TraceDict(const tocsim::Trace& trace) {
  py::dict out;
  for (std::size_t c = 0; c < trace.names.size(); ++c) {
    Array a({static_cast<py::ssize_t>(trace.rows), static_cast<py::ssize_t>(trace.n_robots)});
    std::copy(trace.columns[c].begin(), trace.columns[c].end(), a.mutable_data());
    out[py::str(trace.names[c])] = a;
  }
  return out;
}

py::object Json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// (summary dict, trace dict), which tocsim.Run wraps
py::tuple RunTuple(const tocsim::RunResult& r) {
  return py::make_tuple(Json(r.summary_json), TraceDict(r.trace));
}

tocsim::Settings ToSettings(const std::optional<py::dict>& set) {
  tocsim::Settings settings;
  if (!set) return settings;
  for (const auto& [key, value] : *set) {
    // YAML reads Python's spelling of numbers and strings; lists and bools need YAML's
    py::object v = py::reinterpret_borrow<py::object>(value);
    std::string text;
    if (py::isinstance<py::bool_>(v)) {
      text = v.cast<bool>() ? "true" : "false";
    } else if (py::isinstance<py::str>(v)) {
      text = v.cast<std::string>();
    } else {
      text = py::str(py::module_::import("json").attr("dumps")(v)).cast<std::string>();
    }
    settings.emplace_back(py::str(key).cast<std::string>(), text);
  }
  return settings;
}

// a read-only (rows, cols) view of memory that `owner` keeps alive
py::array ReadOnlyView(const double* data, py::ssize_t rows, py::ssize_t cols, py::handle owner) {
  py::array a(
      py::dtype::of<double>(), {rows, cols},
      {static_cast<py::ssize_t>(cols * sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
      data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

py::dict ParamsDict(const tocsim::RobotParams& p) {
  py::dict d;
  d["m"] = p.m_kg;
  d["J"] = p.J_kgm2;
  d["r"] = p.r_m;
  d["b"] = p.b_m;
  d["c1"] = p.c1;
  d["c2"] = p.c2;
  d["Iw"] = p.Iw_kgm2;
  return d;
}

// edges (E, 2) [i, j] (j receives i), pinned (n,) bool, H = L + diag(p) (n, n), as eq. 20 uses it
py::dict GraphDict(const tocsim::World& w) {
  const int n = w.n_robots();
  const auto edges = w.edges();
  py::array_t<int> e({static_cast<py::ssize_t>(edges.size()), py::ssize_t{2}});
  Array H({n, n});
  py::array_t<bool> pinned(n);
  std::fill(H.mutable_data(), H.mutable_data() + n * n, 0.0);
  std::fill(pinned.mutable_data(), pinned.mutable_data() + n, false);
  auto h = H.mutable_unchecked<2>();
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto [i, j] = edges[k];
    e.mutable_at(k, 0) = i;
    e.mutable_at(k, 1) = j;
    h(j, j) += 1.0;
    h(j, i) -= 1.0;
  }
  for (int i : w.pinned()) {
    pinned.mutable_at(i) = true;
    h(i, i) += 1.0;
  }
  py::dict d;
  d["edges"] = e;
  d["pinned"] = pinned;
  d["H"] = H;
  return d;
}

// `values` as a numpy array of shape (rows, cols) (cols 0: a vector), or None when empty
py::object ArrayOrNone(std::span<const double> values, py::ssize_t rows, py::ssize_t cols) {
  if (values.empty()) return py::none();
  Array a = cols > 0 ? Array({rows, cols}) : Array(rows);
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

// the keyword arguments a Python law asked for (`names`, chosen by tocsim.run from its
// signature): pose (n, 3); q_ref, qdot_ref (n, 2) and leader (5,) with a formation, else None
py::dict PoseKeywords(const tocsim::TickInput& in, int n, const std::vector<std::string>& names) {
  py::dict kw;
  for (const std::string& name : names) {
    if (name == "pose") {
      kw["pose"] = ArrayOrNone(in.pose, n, 3);
    } else if (name == "q_ref") {
      kw["q_ref"] = ArrayOrNone(in.q_ref, n, 2);
    } else if (name == "qdot_ref") {
      kw["qdot_ref"] = ArrayOrNone(in.qdot_ref, n, 2);
    } else if (name == "leader") {
      kw["leader"] = ArrayOrNone(in.leader, 5, 0);
    }
  }
  return kw;
}

// a Python law: controller(t, q, q_r) -> tau (n, 2), or (tau, alpha); with `kwargs` (a subset of
// pose, q_ref, qdot_ref, leader) those are passed as keyword arguments too
tocsim::ControlFn PythonLaw(py::object fn, int n, std::vector<std::string> kwargs) {
  return [fn, n, kwargs](const tocsim::TickInput& in, std::span<double> tau,
                         std::span<double> alpha) {
    Array q({n, 2});
    std::copy(in.q.begin(), in.q.end(), q.mutable_data());
    Array q_r(2);
    q_r.mutable_at(0) = in.q_r[0];
    q_r.mutable_at(1) = in.q_r[1];
    py::object out;
    try {
      out = kwargs.empty() ? fn(in.t_s, q, q_r) : fn(in.t_s, q, q_r, **PoseKeywords(in, n, kwargs));
    } catch (py::error_already_set& e) {
      // Ctrl-C inside the law interrupts the run (nothing written), as it does a built-in law
      if (!e.matches(PyExc_KeyboardInterrupt)) throw;
      e.restore();
      throw tocsim::Interrupt();
    }
    py::object tau_obj = out, alpha_obj = py::none();
    if (py::isinstance<py::tuple>(out) && py::len(out) == 2) {
      tau_obj = out[py::int_(0)];
      alpha_obj = out[py::int_(1)];
    }
    const auto where = [&] {
      char text[64];
      std::snprintf(text, sizeof text, "tick %lld (t = %g s)", static_cast<long long>(in.tick),
                    in.t_s);
      return std::string(text);
    };
    const auto t =
        py::cast<py::array>(py::module_::import("numpy").attr("asarray")(tau_obj, "float64"));
    if (t.ndim() != 2 || t.shape(0) != n || t.shape(1) != 2) {
      throw tocsim::Error(tocsim::Error::Kind::kSimulation, "", 0, "controller",
                          where() + ": the controller returned torques of shape " +
                              py::str(py::tuple(t.attr("shape"))).cast<std::string>() +
                              ", expected (" + std::to_string(n) + ", 2): [tauR, tauL] per robot");
    }
    const Array tc = Array::ensure(t);
    std::copy(tc.data(), tc.data() + 2 * n, tau.begin());
    if (!alpha_obj.is_none()) {
      const Array a =
          Array::ensure(py::module_::import("numpy").attr("asarray")(alpha_obj, "float64"));
      if (!a || a.ndim() != 1 || a.shape(0) != n) {
        throw tocsim::Error(tocsim::Error::Kind::kSimulation, "", 0, "controller",
                            where() +
                                ": the controller returned alpha of the wrong shape, "
                                "expected (" +
                                std::to_string(n) + ",)");
      }
      std::copy(a.data(), a.data() + n, alpha.begin());
    }
  };
}

py::tuple Run(const tocsim::World& w, const std::optional<std::string>& law,
              const std::optional<std::string>& engine, const std::optional<std::string>& out,
              const py::object& controller, bool trace,
              const std::vector<std::string>& controller_kwargs) {
  tocsim::RunOptions o;
  o.law = law.value_or("");
  o.engine = engine.value_or("");
  o.out = out.value_or("");
  o.keep_trace = trace;
  tocsim::RunResult r;
  if (!controller.is_none()) {
    o.controller = PythonLaw(controller, w.n_robots(), controller_kwargs);
    o.controller_name = "python";
    r = tocsim::Run(w, o);  // the law runs Python: keep the GIL
  } else {
    // the GIL is released for the run; every 50 ms of it the loop takes the GIL to let Python
    // handle a signal (Ctrl-C: KeyboardInterrupt stops the run, nothing written)
    auto last = std::chrono::steady_clock::now();
    o.interrupt = [last]() mutable {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(50)) return false;
      last = now;
      py::gil_scoped_acquire gil;
      return PyErr_CheckSignals() != 0;
    };
    py::gil_scoped_release release;
    r = tocsim::Run(w, o);
  }
  return RunTuple(r);
}

// torques from Python as 2n doubles, or an error naming the expected shape
std::vector<double> TorquesFrom(const py::object& obj, int n, const char* what, int cols) {
  const auto a = py::cast<py::array>(py::module_::import("numpy").attr("asarray")(obj, "float64"));
  const bool ok = cols == 2 ? (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == 2)
                            : (a.ndim() == 1 && a.shape(0) == n);
  if (!ok) {
    throw tocsim::Error(tocsim::Error::Kind::kBadInput, "", 0, what,
                        std::string("step: ") + what + " has shape " +
                            py::str(py::tuple(a.attr("shape"))).cast<std::string>() +
                            ", expected (" + std::to_string(n) + (cols == 2 ? ", 2)" : ",)"));
  }
  const Array c = Array::ensure(a);
  return std::vector<double>(c.data(), c.data() + c.size());
}

void RegisterErrors(py::module_& m) {
  static py::exception<tocsim::Error> world_error(m, "WorldError", PyExc_ValueError);
  static py::exception<tocsim::Error> simulation_error(m, "SimulationError", PyExc_RuntimeError);
  world_error.doc() =
      "Bad input: a world file, a setting, a run folder or an argument. str() is the command "
      "line's message; .file, .line and .key locate it (empty / 0 when unknown).";
  simulation_error.doc() =
      "A run failed: a simulation anomaly, a controller that failed or returned bad torques.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const tocsim::Interrupt&) {
      // the KeyboardInterrupt that stopped the run is still pending: raise it
      if (PyErr_Occurred() == nullptr) PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const tocsim::Error& e) {
      const bool bad_input = e.kind() == tocsim::Error::Kind::kBadInput;
      py::object type = bad_input ? py::object(world_error) : py::object(simulation_error);
      py::object exc = type(e.what());
      exc.attr("file") = e.file();
      exc.attr("line") = e.line();
      exc.attr("key") = e.key();
      PyErr_SetObject(type.ptr(), exc.ptr());
    }
  });
}

}  // namespace

PYBIND11_MODULE(_tocsim, m) {
  m.doc() = "tocsim's C++ core (see the package tocsim)";
  m.attr("__version__") = tocsim::Version();
  RegisterErrors(m);

  py::class_<tocsim::World>(m, "World",
                            "A loaded, checked world (immutable). Pickles as its YAML text (a "
                            "relative robot path is then found from the world's file).")
      .def_property_readonly("name", &tocsim::World::name)
      .def_property_readonly("file", &tocsim::World::file)
      .def_property_readonly("n_robots", &tocsim::World::n_robots)
      .def_property_readonly(
          "tau_max", [](const tocsim::World& w) { return w.tau_max_Nm(); }, "N m per wheel")
      .def_property_readonly("dt", &tocsim::World::dt_s, "control tick (s)")
      .def_property_readonly("duration", &tocsim::World::duration_s, "s")
      .def_property_readonly("ticks", &tocsim::World::ticks,
                             "control ticks; a trace has ticks + 1 samples")
      .def_property_readonly("log_every", &tocsim::World::log_every)
      .def_property_readonly("law", &tocsim::World::law)
      .def_property_readonly("engine", &tocsim::World::engine)
      .def_property_readonly("tol", &tocsim::World::tol, "convergence band, fraction of E0")
      .def_property_readonly(
          "params", [](const tocsim::World& w) { return ParamsDict(w.params()); },
          "the URDF's robot: m, J, r, b, c1, c2, Iw (SI)")
      .def(
          "robot_params", [](const tocsim::World& w, int i) { return ParamsDict(w.params(i)); },
          py::arg("robot"), "robot i's own m, J, r, b, c1, c2, Iw (a heterogeneous team)")
      .def(
          "robot_tau_max", [](const tocsim::World& w, int i) { return w.tau_max_Nm(i); },
          py::arg("robot"), "robot i's own torque limit (N m)")
      .def_property_readonly("graph", &GraphDict,
                             "edges (E, 2) [i, j]: j receives i; pinned (n,) bool; H = L + diag(p)")
      .def(
          "reference",
          [](const tocsim::World& w, double t) {
            const auto q = w.reference(t);
            Array a(2);
            a.mutable_at(0) = q[0];
            a.mutable_at(1) = q[1];
            return a;
          },
          py::arg("t"), "reference wheel speeds [wR, wL] (rad/s) at time t")
      .def_property_readonly("source_text", &tocsim::World::source_text,
                             "the YAML that loads this world again (overrides applied)")
      .def(py::pickle(
          [](const tocsim::World& w) { return py::make_tuple(w.source_text(), w.file()); },
          [](const py::tuple& t) {
            return tocsim::World::FromText(t[0].cast<std::string>(),
                                           std::filesystem::path(t[1].cast<std::string>()));
          }))
      .def("__repr__", [](const tocsim::World& w) {
        return "<tocsim.World '" + w.name() + "': " + std::to_string(w.n_robots()) + " robots>";
      });

  m.def(
      "load_world",
      [](const std::filesystem::path& path, const std::optional<py::dict>& set) {
        return tocsim::World::Load(path, ToSettings(set));
      },
      py::arg("path"), py::arg("set") = py::none(),
      "Reads a world file (str or pathlib.Path); set={'tau_max': 0.05, 'graph.topology': "
      "'ring'} overrides keys before the world is checked. Raises WorldError.");
  m.def(
      "parse_world",
      [](const std::string& text, const std::filesystem::path& path,
         const std::optional<py::dict>& set) {
        return tocsim::World::FromText(text, path, ToSettings(set));
      },
      py::arg("text"), py::arg("path"), py::arg("set") = py::none(),
      "A world from YAML text claiming to live at `path` (errors name path:line; a relative "
      "robot path is relative to path's folder). Raises WorldError.");
  m.def(
      "run_many",
      [](const std::vector<tocsim::World>& worlds, const std::optional<std::string>& law,
         const std::optional<std::string>& engine, bool trace, int threads) {
        tocsim::RunOptions o;
        o.law = law.value_or("");
        o.engine = engine.value_or("");
        o.keep_trace = trace;
        std::vector<tocsim::RunResult> results;
        {
          py::gil_scoped_release release;
          results = tocsim::RunMany(worlds, o, threads);
        }
        py::list out;
        for (const tocsim::RunResult& r : results) out.append(RunTuple(r));
        return out;
      },
      py::arg("worlds"), py::arg("law") = py::none(), py::arg("engine") = py::none(),
      py::arg("trace") = true, py::arg("threads") = 0);
  m.def("run", &Run, py::arg("world"), py::arg("law") = py::none(), py::arg("engine") = py::none(),
        py::arg("out") = py::none(), py::arg("controller") = py::none(), py::arg("trace") = true,
        py::arg("controller_kwargs") = std::vector<std::string>{});
  m.def(
      "read_run", [](const std::filesystem::path& dir) { return RunTuple(tocsim::ReadRun(dir)); },
      py::arg("path"));

  py::class_<tocsim::Simulation>(m, "Simulation",
                                 "A run stepped from Python: read wheel_speeds, call step(tau).")
      .def(py::init([](const tocsim::World& w, const std::optional<std::string>& engine,
                       const std::optional<std::string>& out) {
             tocsim::Simulation::Options o;
             o.engine = engine.value_or("");
             o.out = out.value_or("");
             o.controller_name = "python";
             return std::make_unique<tocsim::Simulation>(w, o);
           }),
           py::arg("world"), py::arg("engine") = py::none(), py::arg("out") = py::none())
      .def_property_readonly("world", &tocsim::Simulation::world,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("t", &tocsim::Simulation::t_s, "time of the tick to step (s)")
      .def_property_readonly("tick", &tocsim::Simulation::tick)
      .def_property_readonly("done", &tocsim::Simulation::done)
      .def_property_readonly("graph",
                             [](const tocsim::Simulation& s) { return GraphDict(s.world()); })
      .def_property_readonly(
          "wheel_speeds",
          [](py::object self) {
            const auto& s = self.cast<const tocsim::Simulation&>();
            return ReadOnlyView(s.wheel_speeds().data(), s.world().n_robots(), 2, self);
          },
          "measured [wR, wL] per robot (rad/s; times r_i / r when the wheels differ): a "
          "read-only view that follows the run")
      .def_property_readonly(
          "reference",
          [](const tocsim::Simulation& s) {
            const auto q = s.world().reference(s.t_s());
            Array a(2);
            a.mutable_at(0) = q[0];
            a.mutable_at(1) = q[1];
            return a;
          },
          "reference wheel speeds [wR, wL] (rad/s) now")
      .def_property_readonly(
          "poses",
          [](py::object self) {
            const auto& s = self.cast<const tocsim::Simulation&>();
            return ReadOnlyView(s.poses().data(), s.world().n_robots(), 5, self);
          },
          "true x, y, yaw, v, omega per robot (n, 5): a read-only view that follows the run")
      .def_property_readonly(
          "references",
          [](py::object self) {
            const auto& s = self.cast<const tocsim::Simulation&>();
            return ReadOnlyView(s.references().data(), s.world().n_robots(), 2, self);
          },
          "each robot's wheel-speed reference [wR*, wL*] (n, 2; rad/s): its slot's with a "
          "formation, else the reference for all; error is against it. A read-only view")
      .def_property_readonly("error", &tocsim::Simulation::error, "E now (rad/s), true speeds")
      .def(
          "step",
          [](tocsim::Simulation& s, const py::object& tau, const py::object& alpha) {
            const int n = s.world().n_robots();
            const std::vector<double> t = TorquesFrom(tau, n, "tau", 2);
            const std::vector<double> a =
                alpha.is_none() ? std::vector<double>{} : TorquesFrom(alpha, n, "alpha", 1);
            py::gil_scoped_release release;
            return s.Step(t, a);
          },
          py::arg("tau"), py::arg("alpha") = py::none(),
          "Holds tau (n, 2) [tauR, tauL] over this tick; returns how many were clamped")
      .def("summary", [](const tocsim::Simulation& s) { return Json(s.result().summary_json); })
      .def("result", [](const tocsim::Simulation& s) { return RunTuple(s.result()); });
}
