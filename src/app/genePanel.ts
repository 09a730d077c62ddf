/**
 * "What evolution decided": the picked skeleton's (else the best's) motion genes, shown as its
 * three key poses (side-view stick figures of the gather, the crouch and the stance), its
 * timings and efforts in a sentence, and every motion gene with its interval.
 */
import type { BurstSettings, FigureSegment, Genome, MotionGene } from '../core/body';
import { KEY_POSES, MOTION_GENES, geneBounds, impulseGeneCount, keyPoseSpecs, motionPlan, stickFigure, totalImpulse } from '../core/body';
import type { Task } from '../core/task';

const SVG = 'http://www.w3.org/2000/svg';
/** Side view: metres of the figure's box (forward z by height y) and its drawing size (px). */
const VIEW = { minZ: -0.7, width: 1.4, height: 1.9, pixels: 96 };

function formatGene(gene: MotionGene, value: number): string {
  if (gene.unit === 'rad') return `${((value * 180) / Math.PI).toFixed(0)}°`;
  if (gene.unit === 's') return `${value.toFixed(2)} s`;
  if (gene.unit === 'm') return `${Math.round(value * 100)} cm`;
  return `${Math.round(value * 100)} %`;
}

/** The stance's derived foot shift in words (MotionPlan.stanceFootShift, m), or nothing when there is none. */
export function stanceShift(shift: number): string {
  if (shift === 0) return '';
  const cm = (Math.abs(shift) * 100).toFixed(1);
  return shift > 0
    ? ` Its stance put the weight over the toes, so both feet stand ${cm} cm further forward than their genes say.`
    : ` Its stance put the weight behind the ankles, so both feet stand ${cm} cm further back than their genes say.`;
}

/** The rise's order in words (MotionTiming.riseTrunkLag: a share of the rise; riseLegLag: a share of the legs' part). */
function riseOrder(lag: number, legLag: number): string {
  const share = Math.round(Math.abs(lag) * 100);
  const trunk =
    share === 0
      ? 'legs and trunk together'
      : lag > 0
        ? `the trunk ${share} % of it after the legs`
        : `the trunk ${share} % of it before the legs`;
  const legShare = Math.round(Math.abs(legLag) * 100);
  const legs = legShare === 0 ? 'both legs together' : `the ${legLag > 0 ? 'right' : 'left'} leg ${legShare} % of theirs after the other`;
  return `${trunk}, ${legs}`;
}

function figureSvg(segments: readonly FigureSegment[], caption: string): HTMLElement {
  const figure = document.createElement('figure');
  const svg = document.createElementNS(SVG, 'svg');
  const scale = VIEW.pixels / VIEW.height;
  svg.setAttribute('viewBox', `0 0 ${VIEW.width * scale} ${VIEW.pixels}`);
  svg.setAttribute('role', 'img');
  svg.setAttribute('aria-label', `Key pose: ${caption}, seen from the side, facing right`);
  const ground = document.createElementNS(SVG, 'line');
  ground.setAttribute('class', 'ground');
  ground.setAttribute('x1', '0');
  ground.setAttribute('x2', String(VIEW.width * scale));
  ground.setAttribute('y1', String(VIEW.pixels - 1));
  ground.setAttribute('y2', String(VIEW.pixels - 1));
  svg.append(ground);
  // Centred on the figure's own middle: the poses stand at different places over the seat.
  const zs = segments.flatMap((s) => [s.from[2], s.to[2]]);
  const middle = (Math.min(...zs) + Math.max(...zs)) / 2;
  // Seen from the skeleton's left: its right side is the far one, drawn paler and first.
  const ordered = [...segments].sort((p, q) => Number(q.side === 'R') - Number(p.side === 'R'));
  for (const { from: a, to: b, side } of ordered) {
    const line = document.createElementNS(SVG, 'line');
    if (side === 'R') line.setAttribute('class', 'far');
    line.setAttribute('x1', ((a[2] - middle - VIEW.minZ) * scale).toFixed(1));
    line.setAttribute('y1', (VIEW.pixels - 1 - a[1] * scale).toFixed(1));
    line.setAttribute('x2', ((b[2] - middle - VIEW.minZ) * scale).toFixed(1));
    line.setAttribute('y2', (VIEW.pixels - 1 - b[1] * scale).toFixed(1));
    svg.append(line);
  }
  const head = segments.find((s) => s.body === 'Head');
  if (head) {
    const circle = document.createElementNS(SVG, 'circle');
    circle.setAttribute('cx', ((head.to[2] - middle - VIEW.minZ) * scale).toFixed(1));
    circle.setAttribute('cy', (VIEW.pixels - 1 - head.to[1] * scale).toFixed(1));
    circle.setAttribute('r', (0.1 * scale).toFixed(1));
    svg.append(circle);
  }
  const text = document.createElement('figcaption');
  text.textContent = caption;
  figure.append(svg, text);
  return figure;
}

export class GenePanel {
  private readonly target = document.querySelector('#genes-target') as HTMLParagraphElement;
  private readonly poses = document.querySelector('#key-poses') as HTMLDivElement;
  private readonly timing = document.querySelector('#genes-timing') as HTMLParagraphElement;
  private readonly rows = document.querySelector('#genes-table tbody') as HTMLTableSectionElement;

  /** Nothing to show yet (a new run). */
  clear(): void {
    this.target.textContent = 'After the first generation, the genes of the best skeleton (or the one you pick) appear here.';
    this.poses.replaceChildren();
    this.timing.textContent = '';
    this.rows.replaceChildren();
  }

  /** Skeleton `skeleton` (0-based) of generation `generation`, with its genome. */
  show(generation: number, skeleton: number, picked: boolean, genome: Genome, burst: BurstSettings, task: Task): void {
    const plan = motionPlan(genome, burst);
    const offset = impulseGeneCount(burst);
    const specs = keyPoseSpecs(plan, task.start.pose.rootRotation);
    const who = picked ? 'picked' : 'the best';
    this.target.textContent = `Skeleton ${skeleton + 1} of generation ${generation} (${who}): the motion its genes decide.`;
    this.poses.replaceChildren(...KEY_POSES.map((name) => figureSvg(stickFigure(specs[name]), task.keyPoseLabels[name])));
    const t = plan.timing;
    const pct = (x: number) => `${Math.round(x * 100)} %`;
    const s = (x: number) => `${x.toFixed(2)} s`;
    this.timing.textContent =
      `Gathers from ${s(t.gatherStart)} over ${s(t.gatherSeconds)} at ${pct(t.gatherEffort)} of its strength; ` +
      `once its weight is over a foot, crouches in ${s(t.crouchSeconds)} at ${pct(t.crouchEffort)}, holds it at least ${s(t.crouchHold)}; ` +
      `rises over ${s(t.riseSeconds)} at ${pct(t.riseEffort)}, ${riseOrder(t.riseTrunkLag, t.riseLegLag)}, the trunk leaning ${((t.riseLean * 180) / Math.PI).toFixed(0)}° further at its middle.${stanceShift(plan.stanceFootShift)}${burst.sites.length ? ` Bursts: ${totalImpulse(genome, burst).toFixed(0)} N s in all.` : ' No bursts: the muscles alone.'}`;
    // The intervals are the run's: a task may give genes its own (src/core/task).
    const bounds = geneBounds(burst);
    this.rows.replaceChildren(
      ...MOTION_GENES.map((gene, i) => {
        const value = genome[offset + i]!;
        const min = bounds.min[offset + i]!;
        const max = bounds.max[offset + i]!;
        const row = document.createElement('tr');
        const name = document.createElement('th');
        name.scope = 'row';
        name.textContent = `${gene.name.split('.')[0]}: ${gene.label}`;
        const cell = document.createElement('td');
        cell.textContent = formatGene(gene, value);
        const interval = document.createElement('td');
        interval.textContent = `${formatGene(gene, min)} to ${formatGene(gene, max)}`;
        const where = document.createElement('td');
        const meter = document.createElement('meter');
        meter.min = min;
        meter.max = max;
        meter.value = value;
        meter.title = `${formatGene(gene, value)} in ${interval.textContent}`;
        where.append(meter);
        row.append(name, cell, interval, where);
        return row;
      }),
    );
  }
}
