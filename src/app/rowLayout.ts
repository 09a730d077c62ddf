/**
 * Where the skeletons sit: one row up to 12 on a landscape view (the paper's Fig. 4), else a
 * grid of rows about as wide, in view, as the canvas. Numbering runs left to right, front row
 * first. Pure: no three.js, no DOM.
 */
import type { FitnessBoxes } from '../core/body';

/** Distance between neighbouring skeletons in the row (m). */
export const SPACING = 1.3;

/**
 * Ground (m) between one row's boxes and the next row's: more than a skeleton's height (a
 * fallen one reaches about 1.8 m from its seat) and enough that, seen from ROWS_ELEVATION, a
 * row's boxes and numbers never overlap those of the row behind in the picture, at any
 * population up to 100 and any aspect (the browser tests check it at 100 on a phone).
 */
const ROW_GAP = 2.3;

/** The framing camera's elevation (rad above the horizon) for one row: nearly side on, as in the paper's Fig. 4. */
export const ROW_ELEVATION = 0.22;
/**
 * Its elevation for several rows: steep enough that each row is seen above the one in front
 * (at a shallower angle the back rows' numbers and boxes fall on the middle rows' skeletons).
 */
export const ROWS_ELEVATION = 1.0;

/** A skeleton's seat offset from the world origin (m). */
export interface SeatOffset {
  readonly x: number;
  readonly z: number;
}

export interface RowLayout {
  readonly count: number;
  /** Seat offset of every skeleton, by index (0-based). */
  readonly offsets: readonly SeatOffset[];
  readonly perRow: number;
  readonly rows: number;
  /** Depth of one row (m): its boxes plus ROW_GAP. */
  readonly depth: number;
  readonly boxes: FitnessBoxes;
  /** The framing camera's elevation (rad): ROW_ELEVATION or ROWS_ELEVATION. */
  readonly elevation: number;
}

/**
 * Skeletons per row: one row up to 12 on a landscape view (the paper's Fig. 4), else as many
 * rows as make the grid about as wide, in view, as the canvas.
 */
export function skeletonsPerRow(count: number, aspect: number, boxes: FitnessBoxes): number {
  if (count <= 12 && aspect >= 1.3) return count;
  // Seen from ROWS_ELEVATION, a row takes about its depth times sin(elevation) of the view's
  // height for SPACING of its width per skeleton: this many per row fill the view's aspect.
  const rowHeight = rowDepth(boxes) * Math.sin(ROWS_ELEVATION);
  const perRow = Math.ceil(Math.sqrt((count * rowHeight * Math.max(aspect, 0.4)) / SPACING));
  return Math.max(1, Math.min(count, perRow));
}

/** The seats of `count` skeletons on a view of the given aspect; past a row they wrap into several. */
export function layoutRow(count: number, aspect: number, boxes: FitnessBoxes): RowLayout {
  const perRow = skeletonsPerRow(count, aspect, boxes);
  const rows = Math.ceil(count / perRow);
  const depth = rowDepth(boxes);
  const offsets = Array.from({ length: count }, (_, i) => {
    const r = Math.floor(i / perRow);
    const c = i % perRow;
    const inRow = Math.min(perRow, count - r * perRow);
    return { x: (c - (inRow - 1) / 2) * SPACING, z: -r * depth };
  });
  return { count, offsets, perRow, rows, depth, boxes, elevation: rows > 1 ? ROWS_ELEVATION : ROW_ELEVATION };
}

/** Depth of one row (m): its boxes plus ROW_GAP, so that rows overlap neither on the ground nor in the picture. */
function rowDepth(boxes: FitnessBoxes): number {
  const boxMin = Math.min(boxes.feet.min[2], boxes.hips.min[2], boxes.head.min[2]);
  const boxMax = Math.max(boxes.feet.max[2], boxes.hips.max[2], boxes.head.max[2]);
  return boxMax - boxMin + ROW_GAP;
}
