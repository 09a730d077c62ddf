/**
 * The three.js view: the row of skeletons on a ground plane with soft shadows, each drawn as its
 * 20 bones with joint spheres (skeletonMeshes.ts), its three fitness boxes as wireframes, green
 * when their condition holds (fitnessBoxLines.ts), numbers under the skeletons
 * (numberLabels.ts) and the best and worst balloons (balloons.ts), seen through camera.ts. This
 * file puts them in one scene and draws a pose of a skeleton into all of them.
 */
import * as THREE from 'three';
import type { BodyPose, BoneName, Box, FitnessBoxes, PoseFrame } from '../core/body';
import { FLOATS_PER_FRAME, POSE_FLOATS, createFrameFitness, createPoseFrame, frameFitness, poseFrameFrom } from '../core/body';
import { Balloons } from './balloons';
import type { HorizontalReach } from './camera';
import { CameraRig } from './camera';
import { FEET_HOLD, FitnessBoxLines, HEAD_HOLD, HIPS_HOLD } from './fitnessBoxLines';
import { LABEL_HEIGHT, disposeNumberLabels, numberLabels } from './numberLabels';
import type { RowLayout } from './rowLayout';
import { SPACING, layoutRow } from './rowLayout';
import { SeatMeshes } from './seatMeshes';
import { DETAIL_LEVELS, SkeletonMeshes, SkeletonParts } from './skeletonMeshes';

/** How far (m) a skeleton reaches past its outermost body's centre: the head's radius. */
const REACH_ABOVE_CENTRES = 0.1;

/** Scratch for setPose (module level: drawing a pose allocates nothing). */
const _frame = createPoseFrame();
const _fitness = createFrameFitness();

/** What is drawn for one population: its layout and its meshes. */
interface Row {
  readonly layout: RowLayout;
  readonly group: THREE.Group;
  readonly skeletons: SkeletonMeshes;
  readonly boxes: FitnessBoxLines;
  readonly labels: THREE.Mesh;
  /** The task's seats, or null (the floor alone). */
  readonly seats: SeatMeshes | null;
  /** The seat the row was built for (null: none), to build it again for another aspect. */
  readonly seat: Box | null;
  /** Every skeleton's pose frame as last drawn (FLOATS_PER_FRAME each), and which have one. */
  readonly frames: Float64Array<ArrayBuffer>;
  readonly posed: boolean[];
}

/** Where skeleton number labels sit: on the ground in front of the feet box's left corner. */
function labelPosition(seat: { x: number; z: number }, boxes: FitnessBoxes): THREE.Vector3 {
  return new THREE.Vector3(seat.x + boxes.feet.min[0] + 0.15, 0.15, seat.z + boxes.feet.max[2] + 0.2);
}

/** Renderer names of WebGL drawn on the CPU: Chrome's SwiftShader, Mesa's llvmpipe and softpipe, Windows' basic driver. */
const SOFTWARE_RENDERERS = /swiftshader|llvmpipe|softpipe|software|basic render driver/i;

/**
 * Whether this browser draws WebGL in software (no GPU), from the renderer's name on a probe
 * context that is released at once. False when it cannot tell.
 */
export function softwareRendering(): boolean {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return false;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return SOFTWARE_RENDERERS.test(name);
}

export class StandupView {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  private readonly rig: CameraRig;
  private readonly balloons = new Balloons();
  private readonly parts = new SkeletonParts();
  private readonly sun: THREE.DirectionalLight;
  private row: Row | null = null;
  /** Head centre of every skeleton as last drawn (world frame), for the balloons and tests. */
  readonly heads: THREE.Vector3[] = [];
  /** Highest point (m) of every skeleton as last drawn: the camera frames as high as the shown ones reach. */
  private readonly tops: number[] = [];
  /**
   * Every skeleton's outermost body centres as last drawn (world frame, m): 4 × xyz per skeleton,
   * the least and greatest x, then the least and greatest z. The camera frames as far as the
   * shown ones reach, so that a skeleton fallen beyond its boxes stays in the picture.
   */
  private extremes = new Float64Array(0);
  /** The shown skeletons' horizontal reach (world frame, m), handed to the camera each frame (scratch). */
  private readonly reach: HorizontalReach = { minX: 0, maxX: 0, minZ: 0, maxZ: 0 };
  /** The one skeleton shown during a replay of it alone, or null: every skeleton shown. */
  private solo: number | null = null;
  /** The tinted skeleton (setHighlight), or null. */
  private highlighted: number | null = null;
  /**
   * Something drawn changed since the last render other than the camera (a pose, a box's colour,
   * the highlight, the balloons, the row, the canvas's size): render draws only then or when the
   * camera moved. A still picture drawn 60 times a second took most of two cores in software
   * WebGL (headless Chromium, 1280x800, a finished run of 10), and takes them from the workers.
   */
  private changed = true;
  /** The camera's world and projection matrices as last drawn (see render). */
  private readonly drawnCamera = new Float64Array(32);
  /** Draw every frame, changed or not (the page benchmark's paused playback, see setDrawEveryFrame). */
  private drawEveryFrame = false;

  /** `antialias`: multisampled edges (see the page's `antialias` setting). */
  constructor(container: HTMLElement, antialias: boolean) {
    this.renderer = new THREE.WebGLRenderer({ antialias, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.shadowMap.enabled = true;
    // PCFSoftShadowMap was removed in three r186 (and warns); PCF with a radius softens as well.
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    container.appendChild(this.renderer.domElement);
    this.scene.background = new THREE.Color(0xdfe8f1);
    this.scene.fog = new THREE.Fog(0xdfe8f1, 40, 120);

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8070, 1.4));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(-6, 12, 8);
    sun.castShadow = true;
    sun.shadow.mapSize.set(2048, 2048);
    sun.shadow.radius = 4;
    this.sun = sun;
    this.scene.add(sun, sun.target);

    const ground = new THREE.Mesh(new THREE.PlaneGeometry(300, 300), new THREE.MeshStandardMaterial({ color: 0xc9c2b4, roughness: 0.95 }));
    ground.rotation.x = -Math.PI / 2;
    ground.receiveShadow = true;
    this.scene.add(ground);
    const grid = new THREE.GridHelper(300, 300, 0xb0a898, 0xbdb5a6);
    (grid.material as THREE.Material).opacity = 0.5;
    (grid.material as THREE.Material).transparent = true;
    grid.position.y = 0.001;
    this.scene.add(grid, this.balloons.best, this.balloons.worst);

    this.rig = new CameraRig(this.renderer.domElement);
    new ResizeObserver(() => this.resize(container)).observe(container);
    this.resize(container);
  }

  get camera(): THREE.PerspectiveCamera {
    return this.rig.camera;
  }

  get controls(): CameraRig['controls'] {
    return this.rig.controls;
  }

  private resize(container: HTMLElement): void {
    const w = Math.max(1, container.clientWidth);
    const h = Math.max(1, container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.rig.setAspect(w / h);
    this.changed = true;
    // A row laid out for another shape (a phone turned, a window resized) is laid out again, as
    // many skeletons a row as a page opened at this size puts there, each in the pose it had.
    const row = this.row;
    if (row) {
      const layout = layoutRow(row.layout.count, w / h, row.layout.boxes);
      if (layout.perRow !== row.layout.perRow) this.buildRow(layout, row.seat, row);
    }
  }

  /** Follows the best skeleton (true) or stops following (false). */
  setFollowing(on: boolean): void {
    this.rig.setFollowing(on);
  }

  get isFollowing(): boolean {
    return this.rig.isFollowing;
  }

  /** Back to the starting view: the whole row framed, not following. */
  resetView(): void {
    this.rig.resetView();
  }

  /** The camera has no eased move under way (see CameraRig.settled; for automation). */
  get cameraSettled(): boolean {
    return this.rig.settled;
  }

  /**
   * Draws every frame whether or not the picture changed (`npm run bench:page` times the frames
   * of a paused playback, a picture that would otherwise be drawn once).
   */
  setDrawEveryFrame(on: boolean): void {
    this.drawEveryFrame = on;
  }

  /** Frames the whole population (see CameraRig.frameAll). */
  frameAll(): void {
    this.rig.frameAll();
  }

  /**
   * (Re)builds the row for `count` skeletons, numbered 1..count left to right; past 20 the row
   * wraps into several rows (numbering continues left to right, front row first).
   */
  setPopulation(count: number, boxes: FitnessBoxes, seat: Box | null = null): void {
    this.highlighted = null;
    this.buildRow(layoutRow(count, this.rig.camera.aspect, boxes), seat, null);
  }

  /**
   * Builds the row of `layout` (and its seats), in place of the one drawn; with `keep`, that row
   * laid out again: its skeletons in the poses they had, the highlight and a solo replay kept.
   */
  private buildRow(layout: RowLayout, seat: Box | null, keep: Row | null): void {
    const count = layout.count;
    const boxes = layout.boxes;
    const old = this.row;
    if (old) {
      this.scene.remove(old.group);
      old.skeletons.dispose();
      old.boxes.dispose();
      old.seats?.dispose();
      disposeNumberLabels(old.labels);
    }
    const skeletons = new SkeletonMeshes(this.parts, count);
    const boxLines = new FitnessBoxLines(boxes, layout.offsets);
    const labels = numberLabels(layout.offsets.map((o) => labelPosition(o, boxes)));
    const seats = seat ? new SeatMeshes(seat, layout.offsets) : null;
    const group = new THREE.Group();
    group.add(...skeletons.meshes, ...boxLines.lines, labels, ...(seats?.meshes ?? []));
    this.scene.add(group);
    const frames = new Float64Array(count * FLOATS_PER_FRAME);
    this.row = { layout, group, skeletons, boxes: boxLines, labels, seats, seat, frames, posed: new Array<boolean>(count).fill(false) };
    this.heads.length = 0;
    for (const o of layout.offsets) this.heads.push(new THREE.Vector3(o.x, 1, o.z));
    this.tops.length = 0;
    for (let i = 0; i < count; i++) this.tops.push(0);
    this.extremes = new Float64Array(count * 12);
    layout.offsets.forEach((o, i) => {
      for (let e = 0; e < 4; e++) this.extremes.set([o.x, 0, o.z], i * 12 + e * 3);
    });
    const span = Math.max(6, layout.perRow * SPACING, layout.rows * layout.depth);
    const cam = this.sun.shadow.camera;
    cam.left = -span;
    cam.right = span;
    cam.top = span;
    cam.bottom = -span;
    cam.far = 100;
    cam.updateProjectionMatrix();
    const middle = -((layout.rows - 1) * layout.depth) / 2;
    this.sun.target.position.set(0, 0, middle);
    this.sun.position.set(-6, 14, 8 + middle);
    this.rig.setLayout(layout);
    this.changed = true;
    if (!keep) return;
    for (let i = 0; i < count; i++)
      if (keep.posed[i]) this.setPoseFrame(i, keep.frames.subarray(i * FLOATS_PER_FRAME, (i + 1) * FLOATS_PER_FRAME));
    skeletons.setHighlight(this.highlighted);
    if (this.solo !== null) this.setSolo(this.solo);
  }

  /** How many of the task's seats (props) are drawn: one per skeleton, or 0 for a task without one. */
  seatPropsDrawn(): number {
    const slabs = this.row?.seats?.meshes[0];
    return slabs?.visible ? slabs.count : 0;
  }

  /**
   * Where every shown skeleton's seat, its highest point now (over its head) and its outermost
   * bodies to either side and to the front and back fall in the view, in normalised device
   * coordinates (x, y in [-1, 1] inside the frame), for automation: a thrown or fallen skeleton
   * stays in the picture when every one is inside.
   */
  seatAndTopInView(): [number, number][] {
    const camera = this.rig.camera;
    camera.updateMatrixWorld();
    return (this.row?.layout.offsets ?? []).flatMap((o, i) => {
      if (!this.isShown(i)) return [];
      const head = this.heads[i]!;
      const outermost = [0, 1, 2, 3].map((e) => Array.from(this.extremes.subarray(i * 12 + e * 3, i * 12 + e * 3 + 3)));
      return [[o.x, 0, o.z], [head.x, this.tops[i]!, head.z], ...outermost].map(([x, y, z]): [number, number] => {
        const p = new THREE.Vector3(x, y, z).project(camera);
        return [p.x, p.y];
      });
    });
  }

  /**
   * How tall each shown skeleton is drawn, for automation: from the ground under its head to its
   * highest point, as a share of the view's height (its head's x and z, so that where it stands
   * in depth does not count).
   */
  heightsInView(): number[] {
    const camera = this.rig.camera;
    camera.updateMatrixWorld();
    return (this.row?.layout.offsets ?? []).flatMap((_, i) => {
      if (!this.isShown(i)) return [];
      const head = this.heads[i]!;
      const top = new THREE.Vector3(head.x, this.tops[i]!, head.z).project(camera);
      const ground = new THREE.Vector3(head.x, 0, head.z).project(camera);
      return [(top.y - ground.y) / 2];
    });
  }

  /**
   * How tall a standing skeleton is drawn on each seat, for automation: from the ground to the
   * top of its head box (where a standing head must be), at the box's centre, as a share of the
   * view's height. The framing can be judged before anything stands.
   */
  standingHeightsInView(): number[] {
    const row = this.row;
    if (!row) return [];
    const camera = this.rig.camera;
    camera.updateMatrixWorld();
    const head = row.layout.boxes.head;
    const x = (head.min[0] + head.max[0]) / 2;
    const z = (head.min[2] + head.max[2]) / 2;
    return row.layout.offsets.map((o) => {
      const top = new THREE.Vector3(o.x + x, head.max[1], o.z + z).project(camera);
      const ground = new THREE.Vector3(o.x + x, 0, o.z + z).project(camera);
      return (top.y - ground.y) / 2;
    });
  }

  /**
   * Where each row of skeletons falls in the view, for automation: the lowest and highest y and
   * the least and greatest x (normalised device coordinates) of its boxes' corners and of its
   * numbers, front row first.
   */
  rowExtentsInView(): { bottom: number; top: number; left: number; right: number }[] {
    const row = this.row;
    if (!row) return [];
    const camera = this.rig.camera;
    camera.updateMatrixWorld();
    const { boxes, offsets, perRow, rows } = row.layout;
    const up = new THREE.Vector3(0, 1, 0).applyQuaternion(camera.quaternion);
    const extents: { bottom: number; top: number; left: number; right: number }[] = [];
    for (let r = 0; r < rows; r++) {
      let bottom = Number.POSITIVE_INFINITY;
      let top = Number.NEGATIVE_INFINITY;
      let left = Number.POSITIVE_INFINITY;
      let right = Number.NEGATIVE_INFINITY;
      const add = (p: THREE.Vector3) => {
        p.project(camera);
        bottom = Math.min(bottom, p.y);
        top = Math.max(top, p.y);
        left = Math.min(left, p.x);
        right = Math.max(right, p.x);
      };
      for (const o of offsets.slice(r * perRow, (r + 1) * perRow)) {
        for (const box of [boxes.feet, boxes.hips, boxes.head])
          for (let k = 0; k < 8; k++)
            add(
              new THREE.Vector3(o.x + (k & 1 ? box.max : box.min)[0], (k & 2 ? box.max : box.min)[1], o.z + (k & 4 ? box.max : box.min)[2]),
            );
        // The number faces the camera: its top and bottom edges are half its height along the camera's up.
        const label = labelPosition(o, boxes);
        for (const side of [-1, 1]) add(label.clone().addScaledVector(up, side * (LABEL_HEIGHT / 2)));
      }
      extents.push({ bottom, top, left, right });
    }
    return extents;
  }

  /** Draws skeleton `index` in the given body transforms (BODY_BONES order, or a map). */
  setPose(index: number, bodies: readonly BodyPose[] | ReadonlyMap<BoneName, BodyPose>): void {
    this.setPoseFrame(index, poseFrameFrom(bodies, _frame));
  }

  /**
   * Draws skeleton `index` in a pose frame (the packed layout: see core/body/frames.ts): its
   * bodies, its boxes' colours and its head for the balloons. Allocates nothing.
   */
  setPoseFrame(index: number, frame: PoseFrame): void {
    const row = this.row;
    const offset = row?.layout.offsets[index];
    if (!row || !offset) return;
    if (!row.skeletons.setPose(index, frame, offset.x, offset.z, this.isShown(index))) return;
    this.changed = true;
    row.frames.set(frame, index * FLOATS_PER_FRAME);
    row.posed[index] = true;
    const f = frameFitness(frame, row.layout.boxes, _fitness);
    row.boxes.show(index, (f.feet === 0 ? FEET_HOLD : 0) | (f.hips === 0 ? HIPS_HOLD : 0) | (f.head === 0 ? HEAD_HOLD : 0));
    const head = f.headCenter;
    this.heads[index]!.set(head[0] + offset.x, head[1], head[2] + offset.z);
    let highest = 0;
    for (let o = 1; o < frame.length; o += POSE_FLOATS) highest = Math.max(highest, frame[o]!);
    this.tops[index] = highest + REACH_ABOVE_CENTRES;
    // The outermost body centres: least x, greatest x, least z, greatest z (world frame).
    const at = index * 12;
    let minX = 0;
    let maxX = 0;
    let minZ = 0;
    let maxZ = 0;
    for (let o = POSE_FLOATS; o < frame.length; o += POSE_FLOATS) {
      if (frame[o]! < frame[minX]!) minX = o;
      if (frame[o]! > frame[maxX]!) maxX = o;
      if (frame[o + 2]! < frame[minZ + 2]!) minZ = o;
      if (frame[o + 2]! > frame[maxZ + 2]!) maxZ = o;
    }
    this.setOutermost(at, minX, frame, offset);
    this.setOutermost(at + 3, maxX, frame, offset);
    this.setOutermost(at + 6, minZ, frame, offset);
    this.setOutermost(at + 9, maxZ, frame, offset);
  }

  /** Writes the world position of the body at float `o` of `frame` into extremes[at..at + 2]. */
  private setOutermost(at: number, o: number, frame: PoseFrame, offset: { x: number; z: number }): void {
    this.extremes[at] = frame[o]! + offset.x;
    this.extremes[at + 1] = frame[o + 1]!;
    this.extremes[at + 2] = frame[o + 2]! + offset.z;
  }

  /** The shown skeletons' horizontal reach (world frame, m): their outermost bodies, one head's radius out. */
  private reachShown(): HorizontalReach {
    const r = this.reach;
    r.minX = r.minZ = Number.POSITIVE_INFINITY;
    r.maxX = r.maxZ = Number.NEGATIVE_INFINITY;
    for (let i = 0; i < this.tops.length; i++) {
      if (!this.isShown(i)) continue;
      const at = i * 12;
      r.minX = Math.min(r.minX, this.extremes[at]! - REACH_ABOVE_CENTRES);
      r.maxX = Math.max(r.maxX, this.extremes[at + 3]! + REACH_ABOVE_CENTRES);
      r.minZ = Math.min(r.minZ, this.extremes[at + 8]! - REACH_ABOVE_CENTRES);
      r.maxZ = Math.max(r.maxZ, this.extremes[at + 11]! + REACH_ABOVE_CENTRES);
    }
    return r;
  }

  /** Highest point (m) of the skeletons shown, as last drawn. */
  private highestShown(): number {
    let highest = 0;
    for (let i = 0; i < this.tops.length; i++) if (this.isShown(i)) highest = Math.max(highest, this.tops[i]!);
    return highest;
  }

  /** Tints skeleton `index` (0-based), the one the export and replay panel acts on; null: none. */
  setHighlight(index: number | null): void {
    this.highlighted = index;
    this.row?.skeletons.setHighlight(index);
    this.changed = true;
  }

  /**
   * Shows only skeleton `index` (0-based), its boxes and its balloon, and frames it (eased);
   * null shows every skeleton again and goes back to the view it left. The others are drawn at
   * zero scale, so the instanced meshes keep one draw call each.
   */
  setSolo(index: number | null): void {
    this.solo = index;
    this.changed = true;
    this.row?.boxes.setSolo(index);
    // The numbers are one mesh: alone, the skeleton's number (in the status) is not needed.
    if (this.row) this.row.labels.visible = index === null;
    const seat = index === null ? undefined : this.row?.layout.offsets[index];
    if (seat) this.rig.frameSeat(seat);
    else this.rig.returnHome();
  }

  /** Skeleton `index`'s boxes are drawn (for automation). */
  boxesDrawn(index: number): boolean {
    return this.row?.boxes.isDrawn(index) ?? false;
  }

  /** Every skeleton's seat (x, z in m), by index (for automation). */
  seats(): { x: number; z: number }[] {
    return (this.row?.layout.offsets ?? []).map((o) => ({ x: o.x, z: o.z }));
  }

  isShown(index: number): boolean {
    return this.solo === null || this.solo === index;
  }

  /** The skeleton (0-based) under a point of the canvas, or null. */
  pick(clientX: number, clientY: number): number | null {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.rig.camera);
    return this.row?.skeletons.pick(ray) ?? null;
  }

  /** How many skeletons are drawn standing: all three of their boxes green (the rule Ψ = 0, on the pose drawn). */
  drawnStanding(): number {
    const row = this.row;
    if (!row) return 0;
    const all = FEET_HOLD | HIPS_HOLD | HEAD_HOLD;
    let count = 0;
    for (let i = 0; i < row.layout.count; i++) if (row.boxes.state(i) === all) count++;
    return count;
  }

  /**
   * Where on the page (client px) the origin of body `k` (BODY_BONES order) of skeleton `index`
   * was drawn, at the joint it hangs from, for automation: a click there picks the skeleton.
   */
  bodyOnScreen(index: number, k: number): { x: number; y: number } | null {
    const skeletons = this.row?.skeletons;
    if (!skeletons || index < 0 || index >= this.tops.length) return null;
    const p = skeletons.bodyPosition(index, k, new THREE.Vector3()).project(this.rig.camera);
    const rect = this.renderer.domElement.getBoundingClientRect();
    return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
  }

  /**
   * Scrolls the page so that the scene is in view when less than half of it is: on a phone the
   * scene is above the panel, and a replay started from Table 2 would otherwise play out of sight.
   */
  bringIntoView(): void {
    const scene = this.renderer.domElement.parentElement ?? this.renderer.domElement;
    const r = scene.getBoundingClientRect();
    const visible = Math.max(0, Math.min(r.bottom, window.innerHeight) - Math.max(r.top, 0));
    if (visible < r.height / 2) scene.scrollIntoView({ block: 'nearest' });
  }

  /** How many skeletons the last frame drew at each level of detail (finest first), for automation. */
  drawnPerLevel(): number[] {
    return this.row?.skeletons.drawnPerLevel() ?? new Array<number>(DETAIL_LEVELS).fill(0);
  }

  /** The balloon over the best skeleton and the one over the worst (0-based indices; -1 hides). */
  setBalloons(best: number, worst: number): void {
    this.balloons.set(best, worst);
    this.changed = true;
  }

  /** The skeletons (0-based) the balloons are set over, -1 for none (for automation). */
  balloonSkeletons(): { best: number; worst: number } {
    return { best: this.balloons.bestSkeleton, worst: this.balloons.worstSkeleton };
  }

  /** World position of a balloon, or null when hidden (for automation). */
  balloonPosition(which: 'best' | 'worst'): THREE.Vector3 | null {
    return this.balloons.position(which);
  }

  /**
   * Draws a frame if anything in it changed (see `changed`; the canvas keeps the last one, its
   * drawing buffer preserved); `wallSeconds` since the last call (for the camera's easing).
   * Whether it drew. Allocates nothing.
   */
  render(wallSeconds = 0): boolean {
    this.balloons.place(this.heads, this.solo);
    const camera = this.rig.camera;
    this.rig.update(wallSeconds, this.heads[this.balloons.bestSkeleton], this.highestShown(), this.reachShown());
    camera.updateMatrixWorld();
    let moved = false;
    const world = camera.matrixWorld.elements;
    const projection = camera.projectionMatrix.elements;
    const drawn = this.drawnCamera;
    for (let i = 0; i < 16; i++) {
      if (drawn[i] !== world[i] || drawn[16 + i] !== projection[i]) moved = true;
      drawn[i] = world[i]!;
      drawn[16 + i] = projection[i]!;
    }
    const levels = this.row?.skeletons.prepare(camera, this.renderer.domElement.height) ?? false;
    if (!this.changed && !moved && !levels && !this.drawEveryFrame) return false;
    this.changed = false;
    this.renderer.render(this.scene, camera);
    return true;
  }
}
