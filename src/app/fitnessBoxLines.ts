/**
 * The three fitness boxes of every skeleton (B1 feet, B2 hips, B3 head; section 3) as
 * wireframes: one LineSegments per box kind for the whole row, green where its condition holds.
 *
 * Colours are chosen for contrast against the lit ground (about #c9c2b4 on screen): the lines,
 * unlit, are at least 3:1 against it (WCAG's non-text contrast) in both states, and the two
 * states also differ in lightness, not in hue alone.
 */
import * as THREE from 'three';
import type { Box, FitnessBoxes } from '../core/body';
import type { SeatOffset } from './rowLayout';

/** Dark slate: about 7:1 against the ground. */
const IDLE = new THREE.Color(0x22324a);
/** Dark green: about 3.5:1 against the ground, and lighter than the idle colour. */
const HOLDS = new THREE.Color(0x137333);

type BoxKind = 'feet' | 'hips' | 'head';
/** Box kinds in the order of their bits in a box state. */
const BOX_KINDS: readonly BoxKind[] = ['feet', 'hips', 'head'];

/** Bits of a box state: which of B1, B2, B3 hold. */
export const FEET_HOLD = 1;
export const HIPS_HOLD = 2;
export const HEAD_HOLD = 4;

/** The edges of one box for every seat, as one LineSegments with per-vertex colours. */
function boxRow(box: Box, offsets: readonly SeatOffset[]): { lines: THREE.LineSegments; verticesPerBox: number } {
  const size = new THREE.Vector3(box.max[0] - box.min[0], Math.max(0.004, box.max[1] - box.min[1]), box.max[2] - box.min[2]);
  const edges = new THREE.EdgesGeometry(new THREE.BoxGeometry(size.x, size.y, size.z));
  const one = edges.getAttribute('position');
  const positions = new Float32Array(one.count * 3 * offsets.length);
  const colors = new Float32Array(one.count * 3 * offsets.length);
  offsets.forEach((seat, k) => {
    for (let v = 0; v < one.count; v++) {
      const o = (k * one.count + v) * 3;
      positions[o] = one.getX(v) + (box.min[0] + box.max[0]) / 2 + seat.x;
      positions[o + 1] = one.getY(v) + (box.min[1] + box.max[1]) / 2;
      // Rounded to 32 bits before the shift of rows behind the first, as the row was always drawn.
      positions[o + 2] = Math.fround(one.getZ(v) + (box.min[2] + box.max[2]) / 2) + seat.z;
      colors.set([IDLE.r, IDLE.g, IDLE.b], o);
    }
  });
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  return { lines: new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true })), verticesPerBox: one.count };
}

export class FitnessBoxLines {
  /** One LineSegments per box kind (feet, hips, head). */
  readonly lines: readonly THREE.LineSegments[];
  private readonly verticesPerBox: number;
  /** Last drawn box state per skeleton (FEET_HOLD | HIPS_HOLD | HEAD_HOLD), to touch colours only on change. */
  private readonly states: Uint8Array;
  /** The one skeleton whose boxes are drawn, or null: every skeleton's. */
  private solo: number | null = null;

  constructor(boxes: FitnessBoxes, offsets: readonly SeatOffset[]) {
    const rows = BOX_KINDS.map((kind) => boxRow(boxes[kind], offsets));
    this.lines = rows.map((r) => r.lines);
    this.verticesPerBox = rows[0]!.verticesPerBox;
    this.states = new Uint8Array(offsets.length);
  }

  /** Colours skeleton `index`'s boxes for its box state, if it changed; whether it did. */
  show(index: number, state: number): boolean {
    if (state === this.states[index]) return false;
    this.states[index] = state;
    const per = this.verticesPerBox;
    for (let bit = 0; bit < this.lines.length; bit++) {
      const colour = state & (1 << bit) ? HOLDS : IDLE;
      const attr = this.lines[bit]!.geometry.getAttribute('color') as THREE.BufferAttribute;
      for (let v = 0; v < per; v++) attr.setXYZ(index * per + v, colour.r, colour.g, colour.b);
      attr.needsUpdate = true;
    }
    return true;
  }

  /**
   * Draws only skeleton `index`'s boxes (a replay of it alone), or every skeleton's for null:
   * each seat's edges are contiguous, so a draw range of one seat does it.
   */
  setSolo(index: number | null): void {
    const per = this.verticesPerBox;
    for (const l of this.lines) {
      if (index === null) l.geometry.setDrawRange(0, Number.POSITIVE_INFINITY);
      else l.geometry.setDrawRange(index * per, per);
    }
    this.solo = index;
  }

  /** Skeleton `index`'s boxes are drawn. */
  isDrawn(index: number): boolean {
    return this.solo === null || this.solo === index;
  }

  /** The box state last shown for skeleton `index` (0 for none yet). */
  state(index: number): number {
    return this.states[index] ?? 0;
  }

  dispose(): void {
    for (const l of this.lines) {
      l.geometry.dispose();
      (l.material as THREE.Material).dispose();
    }
  }
}
