// A robot drawn from its URDF visuals, one CopiedMesh per visual for the whole team (copy i is
// robot i), with the wheels turned by their joint angles: the same tree walk as the renderer's
// LinkPoses (src/render/renderer.cpp). World frame: x, y on the ground, z up, metres.
import * as THREE from 'three';
import { CopiedMesh } from './copied_mesh.js';
import { decodeColumn } from './data.js';

// the identity colours of the renderer (src/render/scene.cpp, RobotColor: "tab10", cycled)
const kPalette = [
  [0.89, 0.1, 0.11], [1.0, 0.5, 0.0], [0.17, 0.63, 0.17], [0.58, 0.4, 0.74], [0.09, 0.75, 0.81],
  [0.97, 0.51, 0.75], [0.74, 0.74, 0.13], [0.55, 0.34, 0.29], [0.12, 0.47, 0.71], [0.5, 0.5, 0.5],
];

export function robotColor(i) {
  const c = kPalette[((i % 10) + 10) % 10];
  return new THREE.Color().setRGB(c[0], c[1], c[2], THREE.SRGBColorSpace);
}

export function robotColorBytes(i) {
  return kPalette[((i % 10) + 10) % 10].map((v) => Math.round(v * 255));
}

function matrixOf(a) {
  return new THREE.Matrix4().fromArray(a);  // column-major, as the page data stores it
}

// unit shapes, scaled per visual: a cube, a cylinder along z (URDF's axis), a sphere; `fine` with
// the renderer's tessellation, `coarse` for a large team, whose robots are small on screen (a
// software GL's frame time grows with the vertices: 100 fine burgers are 120 000 of them)
const kShapes = {
  fine: { cylinder: new THREE.CylinderGeometry(1, 1, 1, 32).rotateX(Math.PI / 2), sphere: new THREE.SphereGeometry(1, 24, 16) },
  coarse: { cylinder: new THREE.CylinderGeometry(1, 1, 1, 12).rotateX(Math.PI / 2), sphere: new THREE.SphereGeometry(1, 8, 6) },
};
const unitBox = new THREE.BoxGeometry(1, 1, 1);
const markerDisc = new THREE.CircleGeometry(1, 24);
const ghostRing = new THREE.RingGeometry(1.15, 1.7, 32);
export const kCoarseTeam = 16;  // more robots than this are drawn coarse

// a visual mesh of the page data (file units, flat-shaded like the renderer's: each triangle's
// normal from its winding)
function meshGeometry(m) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(decodeColumn(m.positions), 3));
  g.setIndex(new THREE.BufferAttribute(decodeColumn(m.indices), 1));
  const flat = g.toNonIndexed();
  flat.computeVertexNormals();
  return flat;
}

function shapeOf(v, detail, meshes) {
  if (v.type === 'mesh') return { geom: meshes[v.mesh], scale: new THREE.Vector3(...v.scale) };
  if (v.type === 'box') return { geom: unitBox, scale: new THREE.Vector3(...v.size) };
  if (v.type === 'cylinder') {
    return { geom: kShapes[detail].cylinder, scale: new THREE.Vector3(v.radius, v.radius, v.length) };
  }
  return { geom: kShapes[detail].sphere, scale: new THREE.Vector3(v.radius, v.radius, v.radius) };
}

// the robot's description, with each link's and visual's fixed transforms as matrices
export class RobotModel {
  constructor(desc, { detail = 'fine' } = {}) {
    const meshes = (desc.meshes || []).map(meshGeometry);
    this.links = desc.links.map((l) => ({
      parent: l.parent,
      X_PJ: matrixOf(l.X_PJ),
      axis: new THREE.Vector3(...l.axis),
      wheel: l.wheel,
      visuals: l.visuals.map((v) => {
        const s = shapeOf(v, detail, meshes);
        const S = new THREE.Matrix4().makeScale(s.scale.x, s.scale.y, s.scale.z);
        // X_LGs: the unit shape's pose with its scale; X_LG, rigid, places `shape`, scaled
        return { geom: s.geom, X_LGs: matrixOf(v.X_LG).multiply(S), X_LG: matrixOf(v.X_LG), shape: s.geom.clone().applyMatrix4(S), rgba: v.rgba };
      }),
    }));
    this.X_BL = this.links.map(() => new THREE.Matrix4());
    this.extent = this.computeExtent();
  }

  // every link's pose in the base frame for the given wheel joint angles (rad); parents first
  linkPoses(right, left) {
    const q = new THREE.Matrix4();
    for (let l = 0; l < this.links.length; ++l) {
      const link = this.links[l];
      if (link.parent < 0) {
        this.X_BL[l].copy(link.X_PJ);
        continue;
      }
      const angle = link.wheel === 'right' ? right : link.wheel === 'left' ? left : 0;
      q.makeRotationAxis(link.axis, angle);
      this.X_BL[l].multiplyMatrices(this.X_BL[link.parent], link.X_PJ).multiply(q);
    }
    return this.X_BL;
  }

  // footprint radius about the base z axis, lowest and highest visual point (m), at rest
  computeExtent() {
    const X_BL = this.linkPoses(0, 0);
    let zMin = Infinity;
    let zMax = -Infinity;
    let radius = 0;
    const box = new THREE.Box3();
    for (let l = 0; l < this.links.length; ++l) {
      for (const v of this.links[l].visuals) {
        if (!v.geom.boundingBox) v.geom.computeBoundingBox();
        box.copy(v.geom.boundingBox).applyMatrix4(new THREE.Matrix4().multiplyMatrices(X_BL[l], v.X_LGs));
        zMin = Math.min(zMin, box.min.z);
        zMax = Math.max(zMax, box.max.z);
        const ax = Math.max(Math.abs(box.min.x), Math.abs(box.max.x));
        const ay = Math.max(Math.abs(box.min.y), Math.abs(box.max.y));
        radius = Math.max(radius, Math.hypot(ax, ay));
      }
    }
    if (!Number.isFinite(zMin)) return { radius: 0.1, baseHeight: 0, top: 0.1 };
    return { radius, baseHeight: -zMin, top: zMax - zMin };
  }
}

// the base pose: height, yaw, pitch, roll (URDF rpy: Rz(yaw) Ry(pitch) Rx(roll))
export function basePose(out, x, y, z, yaw, pitch, roll) {
  const cy = Math.cos(yaw), sy = Math.sin(yaw);
  const cp = Math.cos(pitch), sp = Math.sin(pitch);
  const cr = Math.cos(roll), sr = Math.sin(roll);
  out.set(
    cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x,
    sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, y,
    -sp, cp * sr, cp * cr, z,
    0, 0, 0, 1,
  );
  return out;
}

// the team's meshes: one CopiedMesh per visual (copy i is robot i) and one for the colour markers
// on top, each drawn in one call
export class TeamMeshes {
  constructor(model, n, { ghost = false } = {}) {
    this.model = model;
    this.n = n;
    this.group = new THREE.Group();
    this.visualMeshes = [];
    for (const link of model.links) {
      for (const v of link.visuals) {
        const color = new THREE.Color().setRGB(v.rgba[0], v.rgba[1], v.rgba[2], THREE.SRGBColorSpace);
        const opacity = ghost ? 0.28 : v.rgba[3];
        const mat = new THREE.MeshLambertMaterial({ color, transparent: opacity < 1, opacity, depthWrite: !ghost });
        const mesh = new CopiedMesh(v.shape, n, mat);
        this.group.add(mesh);
        this.visualMeshes.push(mesh);
      }
    }
    // identity marker: an unlit disc in the robot's colour 4 mm over its top, centred over the
    // base origin; a ghost's is a ring a little higher, so it haloes the solid robot's disc where
    // they coincide
    this.ghost = ghost;
    const e = model.extent;
    const r = 0.3 * e.radius;
    const marker = (ghost ? ghostRing : markerDisc).clone().applyMatrix4(new THREE.Matrix4().makeScale(r, r, 1));
    this.markerZ = ghost ? e.top + 0.008 : e.top + 0.004;
    this.markers = new CopiedMesh(marker, n, new THREE.MeshBasicMaterial({ vertexColors: true }));
    for (let i = 0; i < n; ++i) this.markers.setColorAt(i, robotColor(i));
    this.group.add(this.markers);
    this.X_WB = Array.from({ length: n }, () => new THREE.Matrix4());
    this.tmp = new THREE.Matrix4();
  }

  // robot i at base pose X_WB with wheel angles (right, left)
  setRobot(i, X_WB, right, left) {
    this.X_WB[i].copy(X_WB);
    const X_BL = this.model.linkPoses(right, left);
    let m = 0;
    for (let l = 0; l < this.model.links.length; ++l) {
      for (const v of this.model.links[l].visuals) {
        this.tmp.multiplyMatrices(X_WB, X_BL[l]).multiply(v.X_LG);
        this.visualMeshes[m++].setMatrixAt(i, this.tmp);
      }
    }
    this.markers.setPositionAt(i, X_WB.elements[12], X_WB.elements[13], this.markerZ);
  }

  commit() {
    for (const mesh of this.visualMeshes) mesh.commit();
    this.markers.commit();
  }

  pickables() {
    return [...this.visualMeshes, this.markers];
  }
}
