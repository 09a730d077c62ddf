/**
 * The camera: orbit controls, the framing of the whole population (as high and as far as the
 * skeletons reach at the moment, eased), following the best skeleton, framing a skeleton replayed alone
 * (and back) and going back to the starting view.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { RowLayout, SeatOffset } from './rowLayout';
import { ROW_ELEVATION } from './rowLayout';

let reducedMotionQuery: MediaQueryList | null = null;

/** The reader asked for less motion (`prefers-reduced-motion`); the query is live, made once. */
export function reducedMotion(): boolean {
  reducedMotionQuery ??= window.matchMedia('(prefers-reduced-motion: reduce)');
  return reducedMotionQuery.matches;
}

/** Scratch for the per-frame follow and framing (module level, as three.js keeps its own). */
const _goal = new THREE.Vector3();
const _corner = new THREE.Vector3();
const _direction = new THREE.Vector3();
const _up = new THREE.Vector3();
const _right = new THREE.Vector3(1, 0, 0);
const _ground: HorizontalReach = { minX: 0, maxX: 0, minZ: 0, maxZ: 0 };

/** A camera placement: where it is and the point it looks at. */
interface View {
  readonly position: THREE.Vector3;
  readonly target: THREE.Vector3;
}

/** Seats (m) on the ground that a framing takes in: the row's, or one skeleton's. */
interface SeatBounds {
  readonly minX: number;
  readonly maxX: number;
  readonly minZ: number;
  readonly maxZ: number;
}

/** How far (world frame, m) the skeletons shown reach on the ground: their outermost bodies. */
export interface HorizontalReach {
  minX: number;
  maxX: number;
  minZ: number;
  maxZ: number;
}

/** What the page's camera frames, every frame, as high and as far as the skeletons reach. */
interface Tracked {
  readonly seats: SeatBounds;
  readonly elevation: number;
}

/** Distance (m) at which an eased move has arrived: the camera is put on its goal. */
const ARRIVED = 1e-3;

/**
 * Room (m) above the highest point of a skeleton: the balloon over its head (0.67 m above the
 * head's centre) and a margin.
 */
const ROOM_ABOVE = 0.6;
/**
 * Rates (1/s) at which the framed height and overhang ease to what the skeletons need: out fast,
 * so a thrown skeleton stays in the picture, back slowly, so the view settles without a jump.
 */
const RISE_RATE = 6;
const FALL_RATE = 1.2;
/** How much farther than the tightest fit a framing stands: a margin round the picture. */
const FRAME_MARGIN = 1.015;
/** Share of a picture's spare height left above the highest point framed (the rest goes to the ground in front). */
const SKY_SHARE = 0.8;
/** Rate (1/s) of the eased moves between framings (to a skeleton replayed alone, and back). */
const MOVE_RATE = 4;

/**
 * A framed extent (m) eased `wallSeconds` towards what is `needed`: out fast, so a thrown or
 * falling skeleton stays in the picture, back slowly, so the view settles without a jump; at
 * once with reduced motion, and put on it once within ARRIVED.
 */
function eased(framed: number, needed: number, wallSeconds: number, reduced: boolean): number {
  const rate = needed > framed ? RISE_RATE : FALL_RATE;
  const next = framed + (needed - framed) * (reduced ? 1 : 1 - Math.exp(-rate * wallSeconds));
  return Math.abs(needed - next) < ARRIVED ? needed : next;
}

export class CameraRig {
  readonly camera = new THREE.PerspectiveCamera(22, 1, 0.05, 300);
  readonly controls: OrbitControls;
  private layout: RowLayout | null = null;
  /** The whole row's seats, as a framing takes them. */
  private rowSeats: SeatBounds = { minX: 0, maxX: 0, minZ: 0, maxZ: 0 };
  /** Keep the best skeleton in the middle of the view. */
  private following = false;
  /**
   * What the page frames, or null once the reader has taken the camera (dragged, zoomed,
   * followed): the framing then stays theirs until Frame all or Reset view.
   */
  private tracked: Tracked | null = null;
  /** Easing to the tracked framing (a skeleton replayed alone, or back from it) rather than sitting on it. */
  private settling = false;
  /** The height (m) framed, eased towards what the skeletons on screen need (`neededTop` last frame). */
  private framedTop = 0;
  private lastNeededTop = 0;
  /**
   * How far (m) the framing reaches past the seats' boxes, to the left, right, back and front,
   * eased towards what the skeletons on screen need (`neededOverhang` last frame): a skeleton
   * fallen beyond its boxes stays in the picture.
   */
  private readonly framedOverhang = [0, 0, 0, 0];
  private readonly lastNeededOverhang = [0, 0, 0, 0];

  /** A fixed view the camera eases to (the reader's own view, back from a solo replay), or null. */
  private goal: View | null = null;
  /**
   * Where a solo replay goes back to: the whole row (tracked) when the page framed it, the
   * reader's own view otherwise; null when no solo replay is framed.
   */
  private home: 'row' | View | null = null;
  /** The placement the tracked framing asks for this frame (scratch). */
  private readonly placement: View = { position: new THREE.Vector3(), target: new THREE.Vector3() };

  constructor(domElement: HTMLElement) {
    this.controls = new OrbitControls(this.camera, domElement);
    // Easing after a drag is motion the reader did not ask for: off with reduced motion.
    this.controls.enableDamping = !reducedMotion();
    // The wheel zooms towards the point under the pointer (the camera moves down the pointer's
    // ray), so a skeleton at the edge of the row can be brought close without panning to it.
    this.controls.zoomToCursor = true;
    // The reader takes the camera: the page stops framing, an eased move stops where it is (the
    // way back from a solo replay is kept).
    this.controls.addEventListener('start', () => {
      this.goal = null;
      this.tracked = null;
      if (this.home === 'row') this.home = null;
    });
  }

  /** The view's aspect changed: a tracked framing follows it (the reader's own view stays). */
  setAspect(aspect: number): void {
    this.camera.aspect = aspect;
    this.camera.updateProjectionMatrix();
    if (this.tracked && !this.settling) this.placeTracked();
  }

  /** A new row of skeletons: framed at once, at the height of standing skeletons. */
  setLayout(layout: RowLayout): void {
    this.layout = layout;
    const xs = layout.offsets.map((o) => o.x);
    const zs = layout.offsets.map((o) => o.z);
    this.rowSeats = { minX: Math.min(...xs), maxX: Math.max(...xs), minZ: Math.min(...zs), maxZ: Math.max(...zs) };
    this.framedTop = this.neededTop(0);
    this.framedOverhang.fill(0);
    this.lastNeededOverhang.fill(0);
    this.frameAll();
  }

  /** Follows the best skeleton (true) or stops following (false). */
  setFollowing(on: boolean): void {
    this.following = on;
    if (!on) return;
    this.tracked = null;
    this.goal = null;
  }

  get isFollowing(): boolean {
    return this.following;
  }

  /** Back to the starting view: the whole row framed, not following. */
  resetView(): void {
    this.following = false;
    this.frameAll();
  }

  /**
   * Frames the whole population, boxes and balloons included, at once, and keeps framing it
   * (as high as the skeletons reach) until the reader takes the camera: every corner of the
   * row's bounding box is brought inside the frustum, from a fixed direction (a little above
   * the row, looking down more when there are rows behind).
   */
  frameAll(): void {
    const layout = this.layout;
    if (!layout?.offsets.length) return;
    this.goal = null;
    this.home = null;
    this.tracked = { seats: this.rowSeats, elevation: layout.elevation };
    this.settling = false;
    this.placeTracked();
  }

  /**
   * Eases the camera to frame the skeleton on `seat` alone (its boxes, and as high as it
   * reaches), at once with reduced motion; `returnHome` later goes back to the view it left.
   */
  frameSeat(seat: SeatOffset): void {
    this.home ??= this.tracked ? 'row' : { position: this.camera.position.clone(), target: this.controls.target.clone() };
    this.tracked = { seats: { minX: seat.x, maxX: seat.x, minZ: seat.z, maxZ: seat.z }, elevation: ROW_ELEVATION };
    this.settling = true;
    this.goal = null;
  }

  /** Eases back to the view frameSeat left, if any: the whole row (framed again) or the reader's own view. */
  returnHome(): void {
    const home = this.home;
    this.home = null;
    if (home === 'row' && this.layout) {
      this.tracked = { seats: this.rowSeats, elevation: this.layout.elevation };
      this.settling = true;
    } else if (home && home !== 'row') {
      this.tracked = null;
      this.goal = home;
    }
  }

  /**
   * No eased move is under way: the framed height is the one the skeletons need and the camera
   * is on its framing, or the reader's own view (for automation).
   */
  get settled(): boolean {
    return (
      !this.settling &&
      !this.goal &&
      this.framedTop === this.lastNeededTop &&
      this.framedOverhang.every((m, side) => m === this.lastNeededOverhang[side])
    );
  }

  /** The camera is on the tracked framing at the height framed now. */
  private placeTracked(): void {
    if (!this.tracked) return;
    this.framing(this.tracked, this.placement);
    const distance = this.placement.position.distanceTo(this.placement.target);
    this.camera.position.copy(this.placement.position);
    this.camera.near = Math.max(0.05, distance / 200);
    this.camera.far = distance * 6 + 50;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(this.placement.target);
  }

  /** The height (m) a framing must reach for skeletons whose highest point is at `highest` (m). */
  private neededTop(highest: number): number {
    const b = this.layout!.boxes;
    // Never below the boxes and the balloons over standing heads.
    return Math.max(b.head.max[1], highest) + ROOM_ABOVE;
  }

  /** The ground a framing of `tracked` takes in before any overhang (world frame, m), into `out`. */
  private seatsGround(tracked: Tracked, out: HorizontalReach): HorizontalReach {
    const b = this.layout!.boxes;
    const s = tracked.seats;
    out.minX = s.minX + b.feet.min[0];
    out.maxX = s.maxX + b.feet.max[0];
    out.minZ = s.minZ + b.head.min[2];
    // The numbers sit in front of the feet boxes.
    out.maxZ = s.maxZ + b.feet.max[2] + 0.4;
    return out;
  }

  /**
   * The camera placement (from the tracked direction) at which the skeletons on its seats,
   * boxes and balloons included, fill the view up to the height and out to the overhang framed
   * now; into `out`. Allocates nothing.
   */
  private framing(tracked: Tracked, out: View): void {
    const ground = this.seatsGround(tracked, _ground);
    const minX = ground.minX - this.framedOverhang[0]!;
    const maxX = ground.maxX + this.framedOverhang[1]!;
    const minZ = ground.minZ - this.framedOverhang[2]!;
    const maxZ = ground.maxZ + this.framedOverhang[3]!;
    const top = this.framedTop;
    const center = out.target.set((minX + maxX) / 2, top / 2, (minZ + maxZ) / 2);
    const elevation = tracked.elevation;
    const direction = _direction.set(0, Math.sin(elevation), Math.cos(elevation));
    const up = _up.set(0, Math.cos(elevation), -Math.sin(elevation));
    const tanV = Math.tan((this.camera.fov * Math.PI) / 360);
    const tanH = tanV * this.camera.aspect;
    // For each corner, the distance along `direction` at which it enters the frustum.
    let distance = 0;
    for (let k = 0; k < 8; k++) {
      const d = this.corner(k, minX, maxX, top, minZ, maxZ).sub(center);
      const along = d.dot(direction);
      distance = Math.max(distance, along + Math.abs(d.dot(_right)) / tanH, along + Math.abs(d.dot(up)) / tanV);
    }
    distance *= FRAME_MARGIN;
    // Where the width decides the distance, the picture has height to spare: most of it goes to
    // the ground in front (SKY_SHARE of it above the highest point), not to a sky over nothing.
    // A move along `up` changes no corner's depth: the room above and below is exact.
    let roomAbove = Number.POSITIVE_INFINITY;
    let roomBelow = Number.POSITIVE_INFINITY;
    for (let k = 0; k < 8; k++) {
      const d = this.corner(k, minX, maxX, top, minZ, maxZ).sub(center);
      const edge = ((distance - d.dot(direction)) * tanV) / FRAME_MARGIN;
      roomAbove = Math.min(roomAbove, edge - d.dot(up));
      roomBelow = Math.min(roomBelow, edge + d.dot(up));
    }
    if (roomAbove > 0 && roomBelow > 0) center.addScaledVector(up, -(roomAbove - SKY_SHARE * (roomAbove + roomBelow)));
    out.position.copy(center).addScaledVector(direction, distance);
  }

  /** Corner `k` (0 to 7) of the box from (minX, 0, minZ) to (maxX, top, maxZ), in scratch. */
  private corner(k: number, minX: number, maxX: number, top: number, minZ: number, maxZ: number): THREE.Vector3 {
    return _corner.set(k & 1 ? maxX : minX, k & 2 ? top : 0, k & 4 ? maxZ : minZ);
  }

  /**
   * Once a frame, `wallSeconds` after the last, with `highest` the highest point (m) of the
   * skeletons shown and `reach` how far they reach on the ground: eases the framed height and
   * overhang towards what they need and keeps the tracked framing on it (eased between framings,
   * unless motion is reduced); or eases to a fixed view; or moves the view sideways with the
   * followed head. Then updates the controls. Allocates nothing.
   */
  update(wallSeconds: number, followed: THREE.Vector3 | undefined, highest: number, reach: HorizontalReach): void {
    const reduced = reducedMotion();
    const tracked = this.tracked;
    if (this.layout) {
      this.lastNeededTop = this.neededTop(highest);
      this.framedTop = eased(this.framedTop, this.lastNeededTop, wallSeconds, reduced);
      if (tracked) {
        const ground = this.seatsGround(tracked, _ground);
        // How far the bodies reach past the seats' ground on each side (none shown: nothing).
        const needed = this.lastNeededOverhang;
        needed[0] = Math.max(0, ground.minX - reach.minX);
        needed[1] = Math.max(0, reach.maxX - ground.maxX);
        needed[2] = Math.max(0, ground.minZ - reach.minZ);
        needed[3] = Math.max(0, reach.maxZ - ground.maxZ);
        for (let side = 0; side < 4; side++)
          this.framedOverhang[side] = eased(this.framedOverhang[side]!, needed[side]!, wallSeconds, reduced);
      }
    }
    const step = reduced ? 1 : 1 - Math.exp(-MOVE_RATE * wallSeconds);
    if (tracked && this.settling) {
      this.framing(tracked, this.placement);
      this.camera.position.lerp(this.placement.position, step);
      this.controls.target.lerp(this.placement.target, step);
      if (
        this.camera.position.distanceTo(this.placement.position) < ARRIVED &&
        this.controls.target.distanceTo(this.placement.target) < ARRIVED
      ) {
        this.settling = false;
        this.placeTracked();
      }
    } else if (tracked) {
      this.placeTracked();
    } else if (this.goal) {
      const goal = this.goal;
      this.camera.position.lerp(goal.position, step);
      this.controls.target.lerp(goal.target, step);
      if (this.camera.position.distanceTo(goal.position) < ARRIVED && this.controls.target.distanceTo(goal.target) < ARRIVED) {
        this.camera.position.copy(goal.position);
        this.controls.target.copy(goal.target);
        this.goal = null;
      }
    } else if (this.following && followed && !this.home) {
      _goal.set(followed.x, 0.9, followed.z);
      const shift = _goal.sub(this.controls.target).multiplyScalar(step);
      this.controls.target.add(shift);
      this.camera.position.add(shift);
    }
    this.controls.update();
  }
}
