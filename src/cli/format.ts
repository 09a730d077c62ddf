/** Text formatting of the Table 2 log for the command line. */
import type { GenerationRecord } from '../core/evolution';

export function formatIndices(indices: readonly number[]): string {
  return indices.length ? indices.join(',') : '-';
}

/** One Table 2 row with progress: g, S*, replaced, passed, standing, best and mean Ψ. */
export function formatGenerationRow(r: GenerationRecord, populationSize: number): string {
  const finite = r.fitness.filter((f) => Number.isFinite(f));
  const best = Math.min(...finite);
  const mean = finite.reduce((a, b) => a + b, 0) / finite.length;
  return [
    `g ${String(r.generation).padStart(3)}`,
    `best ${String(r.best).padStart(3)}`,
    `standing ${String(r.standing).padStart(3)}/${populationSize}`,
    `best Ψ ${best.toFixed(3)}`,
    `mean Ψ ${mean.toFixed(3)}`,
    `replaced ${formatIndices(r.replaced)}`,
    `passed ${formatIndices(r.passed)}`,
  ].join(' | ');
}
