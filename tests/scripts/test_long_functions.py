"""scripts/long-functions.py on small C++ sources: what counts as a function and its length."""
import importlib.util
import os
import subprocess
import sys

SOURCE = os.environ.get("TOCSIM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "long-functions.py")

spec = importlib.util.spec_from_file_location("long_functions", SCRIPT)
lf = importlib.util.module_from_spec(spec)
spec.loader.exec_module(lf)


def found(tmp_path, text):
    path = tmp_path / "x.cpp"
    path.write_text(text)
    return [(first, last, name) for first, last, name in lf.functions(str(path))]


def test_a_multi_line_signature_counts_from_its_first_line(tmp_path):
    text = "namespace a {\nint F(int x,\n      int y) {\n  return x + y;\n}\n}  // namespace a\n"
    assert found(tmp_path, text) == [(2, 5, "F")]


def test_methods_constructors_and_member_initializers(tmp_path):
    text = (
        "struct S {\n"                     # 1
        " public:\n"                       # 2
        "  S(int v) : a_{v}, b_(v) {\n"    # 3
        "    if (v) { a_ = 1; }\n"         # 4
        "  }\n"                            # 5
        "  int a() const { return a_; }\n" # 6
        "  int a_{0};\n"                   # 7
        "  int b_ = 2;\n"                  # 8
        "};\n"                             # 9
        "void S2(const std::vector<int>& v = {}) {}\n"  # 10
    )
    assert found(tmp_path, text) == [(3, 5, "S"), (6, 6, "a"), (10, 10, "S2")]


def test_literals_comments_and_data_are_not_functions(tmp_path):
    text = (
        "// void Commented() {\n"
        "const char* kShader = R\"(void main() { })\";\n"
        "const std::vector<int> kTable = {1, 2, 3};\n"
        "const auto kLambda = [](int x) { return x; };\n"
        "char c = '{';\n"
        "void Real() { const char* s = \"}\"; }\n"
    )
    assert found(tmp_path, text) == [(6, 6, "Real")]


def test_exit_code_says_whether_a_function_is_too_long(tmp_path):
    body = "".join("  x += %d;\n" % k for k in range(5))
    (tmp_path / "f.cpp").write_text("void Long(int x) {\n" + body + "}\n")
    run = lambda n: subprocess.run([sys.executable, SCRIPT, "--max", str(n), str(tmp_path)],
                                   capture_output=True, text=True)
    too_long = run(6)
    assert too_long.returncode == 1
    assert "f.cpp:1: Long: 7 lines" in too_long.stdout
    assert run(7).returncode == 0
