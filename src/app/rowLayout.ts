/**
 * Where the skeletons sit: one row up to 12 on a landscape view (the paper's Fig. 4), else the
 * grid of rows that shows them largest in the canvas. Numbering runs left to right, front row
 * first. Pure: no three.js, no DOM.
 */
import type { FitnessBoxes } from '../core/body';

/**
 * Distance between neighbouring skeletons in the row (m): the feet boxes (0.8 m wide) 5 cm
 * apart. The row's width decides how large a landscape view draws it: at 1.3 m a standing
 * skeleton was 15 % of a 1280x800 page's scene, at 0.85 m it is 23 to 27 % (each skeleton is
 * simulated alone: a fallen one lies across its neighbours' boxes in the picture only).
 */
export const SPACING = 0.85;

/**
 * Ground (m) between one row's boxes and the next row's: a lane for a skeleton fallen to its
 * full length (about 1.8 m from its seat), and enough that, seen from elevationFor(rows), a row's
 * boxes and numbers never overlap those of the row behind in the picture, at any population up
 * to 100 and any aspect (the browser tests check it at 100 on a phone and 20 on a laptop).
 */
const ROW_GAP = 3.1;

/**
 * The framing camera's elevation (rad above the horizon) for one row: nearly side on, as in the
 * paper's Fig. 4, a little above it so that the boxes' depth reads.
 */
export const ROW_ELEVATION = 0.18;
/**
 * Its elevation for a few rows (up to FEW_ROWS): low, 34° (a phone watches a get-up from the side,
 * not from above), yet steep enough that each row's boxes and numbers are above the head boxes
 * of the row in front in the picture (ROW_GAP is chosen for it).
 */
export const ROWS_ELEVATION = 0.6;
/** Rows seen from ROWS_ELEVATION; each row beyond raises the view by ROWS_ELEVATION_STEP, up to MAX_ROWS_ELEVATION. */
const FEW_ROWS = 4;
const ROWS_ELEVATION_STEP = 0.1;
/**
 * The steepest view (rad, 57°): far rows look smaller, so that the gap between rows in the
 * picture shrinks row by row; at 7 or 8 rows (100 skeletons on a phone) only a view from higher
 * keeps the back rows apart.
 */
const MAX_ROWS_ELEVATION = 1.0;

/** The framing camera's elevation for a layout of this many rows. */
export function elevationFor(rows: number): number {
  if (rows <= 1) return ROW_ELEVATION;
  return Math.min(MAX_ROWS_ELEVATION, ROWS_ELEVATION + ROWS_ELEVATION_STEP * Math.max(0, rows - FEW_ROWS));
}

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
  /** The framing camera's elevation (rad): elevationFor(rows). */
  readonly elevation: number;
}

/** Room (m) the framing keeps above a standing head box: the balloons (camera.ts's ROOM_ABOVE). */
const ROOM_ABOVE_HEADS = 0.6;

/**
 * Skeletons per row: one row up to 12 on a landscape view (the paper's Fig. 4), else the grid
 * that shows the skeletons largest: for each number per row, the grid's width (SPACING a
 * skeleton, and a feet box) and its height seen from elevationFor(rows) (each row's depth behind
 * the one in front, and the front row's boxes and balloons standing up from it) give the scale
 * at which it fits the view's aspect; the largest scale wins (the fewest rows among equals).
 */
export function skeletonsPerRow(count: number, aspect: number, boxes: FitnessBoxes): number {
  if (count <= 12 && aspect >= 1.3) return count;
  const depth = rowDepth(boxes);
  const boxWidth = boxes.feet.max[0] - boxes.feet.min[0];
  const standing = boxes.head.max[1] + ROOM_ABOVE_HEADS;
  let best = count;
  let bestScale = 0;
  for (let perRow = count; perRow >= 1; perRow--) {
    const rows = Math.ceil(count / perRow);
    const elevation = elevationFor(rows);
    const sin = Math.sin(elevation);
    const cos = Math.cos(elevation);
    const width = (perRow - 1) * SPACING + boxWidth;
    const height = (rows - 1) * depth * sin + (depth - ROW_GAP) * sin + standing * cos;
    const scale = Math.min(aspect / width, 1 / height);
    if (scale > bestScale * 1.0001) {
      best = perRow;
      bestScale = scale;
    }
  }
  return best;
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
  return { count, offsets, perRow, rows, depth, boxes, elevation: elevationFor(rows) };
}

/** Depth of one row (m): its boxes plus ROW_GAP, so that rows overlap neither on the ground nor in the picture. */
function rowDepth(boxes: FitnessBoxes): number {
  const boxMin = Math.min(boxes.feet.min[2], boxes.hips.min[2], boxes.head.min[2]);
  const boxMax = Math.max(boxes.feet.max[2], boxes.hips.max[2], boxes.head.max[2]);
  return boxMax - boxMin + ROW_GAP;
}
