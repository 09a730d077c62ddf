/**
 * Evolution strategies with a Gaussian search distribution N(m, σ²C), written from the
 * published algorithm: N. Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772
 * (Appendix A, the (μ/μ_W, λ)-CMA-ES; equation numbers below are the tutorial's). Three members:
 *
 * - `cmaes`: full CMA-ES: weighted recombination (41), cumulative step-size adaptation, CSA
 *   (43, 44), rank-one and rank-μ covariance update (45, 47), default parameters of Table 1
 *   (48-56) with positive weights only (no active, negative-weight update);
 * - `sep-cmaes`: separable CMA-ES (R. Ros and N. Hansen, "A Simple Modification in CMA-ES
 *   Achieving Linear Time and Space Complexity", PPSN X, 2008): C restricted to its diagonal,
 *   the learning rates c_1 and c_μ multiplied by (n + 2) / 3 as that paper gives;
 * - `es`: the isotropic (μ/μ_W, λ)-ES with CSA, the same update with C fixed at the identity:
 *   step-size control without covariance learning, the baseline against which covariance
 *   adaptation shows its worth (tests/strategies.test.ts, the ill-conditioned ellipsoid).
 *
 * λ is the population η. The search runs in normalised coordinates (0 at each gene's lower
 * bound, 1 at its upper). Box constraints: a sample outside [0, 1] is mirrored back in
 * (box.ts), and the mirrored point is both the genome evaluated and the sample the update uses
 * (a repair, as pycma's BoundTransform repairs a sample into its invertible domain), so the
 * mean, a weighted mean of repaired samples, always lies in the box; no penalty and no
 * resampling. Updating with the unmirrored sample instead (the objective composed with the
 * mirror, a periodic function on R^n) let the mean wander into far mirror copies of the box and
 * σ grow without end on the sphere (1 seed in 10 in the tests' setting): the mirror images of an
 * optimum form a lattice 2 apart, and a σ near that spacing sees no signal. The initial mean is
 * a point uniform in [0, 1]^n (like the paper's initial genomes), the initial σ the `sigma`
 * setting. Ranking is by Ψ with ties by index and NaN last (`rank`): only ranks count,
 * so the 1000 of a skeleton that never came to rest is just the worst rank.
 */
import { genesOfPoint, mirrorIntoUnit } from './box';
import { symmetricEigen } from './eigen';
import type { EvolutionSettings, GenerationRecord, Strategy } from './evolution';
import { rank } from './evolution';
import type { Genome } from './genome';
import { Rng } from './rng';

/** The strategies of this module. */
export type GaussianStrategyName = 'es' | 'cmaes' | 'sep-cmaes';

/** The strategy parameters of Table 1 for a dimension n and offspring number λ. */
export interface GaussianParameters {
  readonly lambda: number;
  /** μ = ⌊λ/2⌋ parents recombined. */
  readonly mu: number;
  /** Recombination weights w_1 ≥ … ≥ w_μ > 0, summing to 1 (49, 53). */
  readonly weights: readonly number[];
  /** Variance-effective selection mass μ_eff = 1 / Σ w_i². */
  readonly muEff: number;
  /** c_σ and d_σ: learning rate and damping of the step-size path (55). */
  readonly cSigma: number;
  readonly dSigma: number;
  /** c_c: learning rate of the covariance path (56). */
  readonly cC: number;
  /** c_1 and c_μ: learning rates of the rank-one and rank-μ updates (0 for `es`). */
  readonly c1: number;
  readonly cMu: number;
  /** E‖N(0, I)‖ ≈ √n (1 − 1/(4n) + 1/(21n²)). */
  readonly chiN: number;
}

/** Table 1's defaults (with λ given), and the separable variant's faster covariance learning. */
export function gaussianParameters(name: GaussianStrategyName, n: number, lambda: number): GaussianParameters {
  const mu = Math.floor(lambda / 2);
  const raw = Array.from({ length: mu }, (_, i) => Math.log((lambda + 1) / 2) - Math.log(i + 1));
  const sum = raw.reduce((a, b) => a + b, 0);
  const weights = raw.map((w) => w / sum);
  const muEff = 1 / weights.reduce((a, w) => a + w * w, 0);
  const cSigma = (muEff + 2) / (n + muEff + 5);
  const dSigma = 1 + 2 * Math.max(0, Math.sqrt((muEff - 1) / (n + 1)) - 1) + cSigma;
  const cC = (4 + muEff / n) / (n + 4 + (2 * muEff) / n);
  const alphaCov = 2;
  let c1 = alphaCov / ((n + 1.3) ** 2 + muEff);
  let cMu = Math.min(1 - c1, (alphaCov * (muEff - 2 + 1 / muEff)) / ((n + 2) ** 2 + (alphaCov * muEff) / 2));
  if (name === 'sep-cmaes') {
    // Ros and Hansen (2008): a diagonal C has n degrees of freedom instead of n(n+1)/2 and can
    // be learnt (n + 2) / 3 times faster; the sum stays below 1.
    c1 = Math.min(1, (c1 * (n + 2)) / 3);
    cMu = Math.min(1 - c1, (cMu * (n + 2)) / 3);
  }
  if (name === 'es') {
    c1 = 0;
    cMu = 0;
  }
  const chiN = Math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n));
  return { lambda, mu, weights, muEff, cSigma, dSigma, cC, c1, cMu, chiN };
}

// ---------------------------------------------------------------------------------------------
// The covariance C: the identity (es), a diagonal (sep-cmaes) or a full matrix (cmaes)

/** The part of the update that depends on how C is represented. */
interface Covariance {
  /** y = C^½ z: a sample of N(0, C) from one of N(0, I). */
  scale(z: readonly number[]): number[];
  /** C^−½ y, the whitened step of the σ path (43). */
  whiten(y: readonly number[]): number[];
  /** trace(C) / n, the mean variance per coordinate. */
  meanVariance(): number;
  /**
   * Eq. 47 with positive weights: C ← (1 + c_1 δ(h_σ) − c_1 − c_μ) C + c_1 p_c p_cᵀ + c_μ Σ w_i y_i y_iᵀ,
   * δ(h_σ) = (1 − h_σ) c_c (2 − c_c).
   */
  update(decay: number, c1: number, pathC: readonly number[], cMu: number, weights: readonly number[], steps: readonly (readonly number[])[]): void;
}

class IdentityCovariance implements Covariance {
  scale(z: readonly number[]): number[] {
    return [...z];
  }
  whiten(y: readonly number[]): number[] {
    return [...y];
  }
  meanVariance(): number {
    return 1;
  }
  update(): void {}
}

class DiagonalCovariance implements Covariance {
  /** The diagonal of C. */
  readonly variances: number[];
  constructor(variances: readonly number[]) {
    this.variances = [...variances];
  }
  scale(z: readonly number[]): number[] {
    return z.map((v, i) => Math.sqrt(this.variances[i]!) * v);
  }
  whiten(y: readonly number[]): number[] {
    return y.map((v, i) => v / Math.sqrt(this.variances[i]!));
  }
  meanVariance(): number {
    return this.variances.reduce((a, b) => a + b, 0) / this.variances.length;
  }
  update(decay: number, c1: number, pathC: readonly number[], cMu: number, weights: readonly number[], steps: readonly (readonly number[])[]): void {
    for (let i = 0; i < this.variances.length; i++) {
      let rankMu = 0;
      steps.forEach((y, k) => (rankMu += weights[k]! * y[i]! * y[i]!));
      this.variances[i] = decay * this.variances[i]! + c1 * pathC[i]! * pathC[i]! + cMu * rankMu;
    }
  }
}

/**
 * The smallest eigenvalue kept, relative to the largest: rounding can leave an eigenvalue of a
 * nearly singular C at or below 0, and C^−½ needs a positive one (a condition number of 1e14
 * is where CMA-ES implementations stop anyway).
 */
const MIN_EIGENVALUE_RATIO = 1e-14;

class FullCovariance implements Covariance {
  private readonly n: number;
  /** C, row-major, exactly symmetric. */
  readonly matrix: Float64Array;
  /** C = B D² Bᵀ: B's columns the eigenvectors, D the square roots of the eigenvalues. */
  private basis: Float64Array = new Float64Array(0);
  private roots: Float64Array = new Float64Array(0);

  constructor(rows: readonly (readonly number[])[]) {
    this.n = rows.length;
    this.matrix = Float64Array.from(rows.flat());
    this.decompose();
  }

  /** C as rows, for the saved state. */
  rows(): number[][] {
    return Array.from({ length: this.n }, (_, i) => Array.from(this.matrix.subarray(i * this.n, (i + 1) * this.n)));
  }

  /** Every generation: the state then holds C alone, and a resumed run recomputes B and D bit for bit. */
  private decompose(): void {
    const { values, vectors } = symmetricEigen(this.matrix, this.n);
    const largest = Math.max(...values);
    this.basis = vectors;
    this.roots = values.map((v) => Math.sqrt(Math.max(v, largest * MIN_EIGENVALUE_RATIO)));
  }

  scale(z: readonly number[]): number[] {
    const { n, basis, roots } = this;
    const dz = z.map((v, j) => roots[j]! * v);
    return Array.from({ length: n }, (_, i) => {
      let s = 0;
      for (let j = 0; j < n; j++) s += basis[i * n + j]! * dz[j]!;
      return s;
    });
  }

  whiten(y: readonly number[]): number[] {
    const { n, basis, roots } = this;
    const coordinates = Array.from({ length: n }, (_, j) => {
      let s = 0;
      for (let i = 0; i < n; i++) s += basis[i * n + j]! * y[i]!;
      return s / roots[j]!;
    });
    return Array.from({ length: n }, (_, i) => {
      let s = 0;
      for (let j = 0; j < n; j++) s += basis[i * n + j]! * coordinates[j]!;
      return s;
    });
  }

  meanVariance(): number {
    let trace = 0;
    for (let i = 0; i < this.n; i++) trace += this.matrix[i * this.n + i]!;
    return trace / this.n;
  }

  update(decay: number, c1: number, pathC: readonly number[], cMu: number, weights: readonly number[], steps: readonly (readonly number[])[]): void {
    const { n, matrix } = this;
    for (let i = 0; i < n; i++) {
      for (let j = i; j < n; j++) {
        let rankMu = 0;
        steps.forEach((y, k) => (rankMu += weights[k]! * y[i]! * y[j]!));
        const v = decay * matrix[i * n + j]! + c1 * pathC[i]! * pathC[j]! + cMu * rankMu;
        matrix[i * n + j] = v;
        matrix[j * n + i] = v;
      }
    }
    this.decompose();
  }
}

// ---------------------------------------------------------------------------------------------
// The strategy and its state

interface GaussianStateFields {
  /** Generations told so far. */
  readonly generation: number;
  readonly rng: ReturnType<Rng['state']>;
  /** The mean m, normalised coordinates (inside [0, 1]^n: a weighted mean of mirrored samples). */
  readonly mean: number[];
  /** The step size σ, normalised coordinates (a fraction of each gene's range). */
  readonly sigma: number;
  /** The σ path p_σ (43). */
  readonly pathSigma: number[];
  /** The samples of the next generation, x_k = m + σ C^½ z_k mirrored into [0, 1]^n, by skeleton index; their genomes are what `ask` returns. */
  readonly samples: number[][];
}

/** The state of `es`: no covariance. */
export interface EsState extends GaussianStateFields {
  readonly kind: 'es';
}

/** The state of `cmaes`: the covariance path and the full C (B and D are recomputed from it). */
export interface CmaEsState extends GaussianStateFields {
  readonly kind: 'cmaes';
  /** The covariance path p_c (45). */
  readonly pathC: number[];
  /** C, n rows of n, symmetric positive definite. */
  readonly covariance: number[][];
}

/** The state of `sep-cmaes`: the covariance path and the diagonal of C. */
export interface SepCmaEsState extends GaussianStateFields {
  readonly kind: 'sep-cmaes';
  readonly pathC: number[];
  /** The diagonal of C, all positive. */
  readonly variances: number[];
}

export type GaussianState = EsState | CmaEsState | SepCmaEsState;

/** Whether a strategy name is one of this module's. */
export function isGaussianStrategy(name: string): name is GaussianStrategyName {
  return name === 'es' || name === 'cmaes' || name === 'sep-cmaes';
}

function covarianceOf(state: GaussianState): Covariance {
  switch (state.kind) {
    case 'es':
      return new IdentityCovariance();
    case 'sep-cmaes':
      return new DiagonalCovariance(state.variances);
    case 'cmaes':
      return new FullCovariance(state.covariance);
  }
}

const norm = (v: readonly number[]) => Math.sqrt(v.reduce((a, x) => a + x * x, 0));

/** `es`, `cmaes` and `sep-cmaes` behind the loop's ask/tell interface. */
export class GaussianStrategy implements Strategy {
  readonly settings: EvolutionSettings;
  readonly name: GaussianStrategyName;
  readonly parameters: GaussianParameters;
  private readonly n: number;
  private readonly rng: Rng;
  private readonly covariance: Covariance;
  private generation: number;
  private mean: number[];
  private sigma: number;
  private pathSigma: number[];
  private pathC: number[];
  private samples: number[][];
  private genomes: Genome[];

  private constructor(settings: EvolutionSettings, state: GaussianState) {
    const n = settings.bounds.min.length;
    if (!isGaussianStrategy(settings.strategy)) throw new Error(`GaussianStrategy: strategy ${settings.strategy} is not es, cmaes or sep-cmaes`);
    if (state.kind !== settings.strategy) throw new Error(`fromState: the state is of strategy ${state.kind}, the settings say ${settings.strategy}`);
    if (state.samples.length !== settings.populationSize) {
      throw new Error(`fromState: the state has ${state.samples.length} samples, the settings ${settings.populationSize} skeletons`);
    }
    if (state.mean.length !== n) throw new Error(`fromState: the state's mean has ${state.mean.length} coordinates, the genome ${n} genes`);
    if (!(state.sigma > 0)) throw new Error(`fromState: σ must be positive, got ${state.sigma}`);
    this.settings = settings;
    this.name = settings.strategy;
    this.parameters = gaussianParameters(this.name, n, settings.populationSize);
    this.n = n;
    this.rng = Rng.fromState(state.rng);
    this.covariance = covarianceOf(state);
    this.generation = state.generation;
    this.mean = [...state.mean];
    this.sigma = state.sigma;
    this.pathSigma = [...state.pathSigma];
    this.pathC = state.kind === 'es' ? new Array<number>(n).fill(0) : [...state.pathC];
    this.samples = state.samples.map((x) => [...x]);
    this.genomes = this.samples.map((x) => genesOfPoint(x, settings.bounds));
  }

  /** A new run: the mean uniform in [0, 1]^n, σ = settings.sigma, C = I, both paths 0, then the first λ samples. */
  static create(settings: EvolutionSettings, seed: number): GaussianStrategy {
    const rng = new Rng(seed);
    const n = settings.bounds.min.length;
    const mean = Array.from({ length: n }, () => rng.next());
    const zeros = () => new Array<number>(n).fill(0);
    const common = { generation: 0, rng: rng.state(), mean, sigma: settings.sigma, pathSigma: zeros(), samples: [] as number[][] };
    const initial: GaussianState =
      settings.strategy === 'cmaes'
        ? { ...common, kind: 'cmaes', pathC: zeros(), covariance: Array.from({ length: n }, (_, i) => zeros().map((_, j) => (i === j ? 1 : 0))) }
        : settings.strategy === 'sep-cmaes'
          ? { ...common, kind: 'sep-cmaes', pathC: zeros(), variances: new Array<number>(n).fill(1) }
          : { ...common, kind: 'es' };
    // λ placeholder samples at the mean, replaced at once by the first generation's.
    const strategy = new GaussianStrategy(settings, { ...initial, samples: Array.from({ length: settings.populationSize }, () => mean) });
    strategy.sampleNextGeneration();
    return strategy;
  }

  /** Continues a run from a saved state (`state()`), exactly as if it had never stopped. */
  static fromState(settings: EvolutionSettings, state: GaussianState): GaussianStrategy {
    return new GaussianStrategy(settings, state);
  }

  ask(): readonly Genome[] {
    return this.genomes;
  }

  /**
   * Ranks the samples by Ψ, moves the mean to the weighted mean of the best μ, adapts σ and C,
   * logs the Table 2 row and samples the next λ genomes. Every skeleton is resampled (comma
   * selection: no genome survives a generation), so the row lists all as replaced, worst first.
   */
  tell(fitness: readonly number[]): GenerationRecord {
    const lambda = this.samples.length;
    if (fitness.length !== lambda) throw new Error(`tell: expected ${lambda} fitness values, got ${fitness.length}`);
    const { mu, weights, muEff, cSigma, dSigma, cC, c1, cMu, chiN } = this.parameters;
    const n = this.n;
    this.generation++;
    const ranking = rank(fitness);
    // y_i = (x_i:λ − m) / σ for the μ best (41).
    const steps = ranking.slice(0, mu).map((k) => this.samples[k]!.map((x, i) => (x - this.mean[i]!) / this.sigma));
    const stepW = Array.from({ length: n }, (_, i) => steps.reduce((a, y, k) => a + weights[k]! * y[i]!, 0));
    this.mean = this.mean.map((m, i) => m + this.sigma * stepW[i]!);
    // Cumulative step-size adaptation (43, 44), with C^−½ of the C the samples came from.
    const whitened = this.covariance.whiten(stepW);
    const sigmaRate = Math.sqrt(cSigma * (2 - cSigma) * muEff);
    this.pathSigma = this.pathSigma.map((p, i) => (1 - cSigma) * p + sigmaRate * whitened[i]!);
    const pathSigmaNorm = norm(this.pathSigma);
    // h_σ stalls the covariance path while ‖p_σ‖ is large (σ too small: the path would overshoot).
    const hSigma = pathSigmaNorm / Math.sqrt(1 - (1 - cSigma) ** (2 * (this.generation + 1))) < (1.4 + 2 / (n + 1)) * chiN ? 1 : 0;
    const cRate = hSigma * Math.sqrt(cC * (2 - cC) * muEff);
    this.pathC = this.pathC.map((p, i) => (1 - cC) * p + cRate * stepW[i]!);
    const deltaH = (1 - hSigma) * cC * (2 - cC);
    this.covariance.update(1 + c1 * deltaH - c1 - cMu, c1, this.pathC, cMu, weights, steps);
    this.sigma *= Math.exp((cSigma / dSigma) * (pathSigmaNorm / chiN - 1));
    this.sampleNextGeneration();
    const standing = fitness.filter((f) => f === 0).length;
    return {
      generation: this.generation,
      best: ranking[0]! + 1,
      worst: ranking[lambda - 1]! + 1,
      replaced: [...ranking].reverse().map((i) => i + 1),
      passed: [],
      fitness: [...fitness],
      standing,
      sigma: this.meanStepSize(),
    };
  }

  /** σ·√(trace C / n): the mean standard deviation per normalised coordinate of the next samples. */
  meanStepSize(): number {
    return this.sigma * Math.sqrt(this.covariance.meanVariance());
  }

  state(): GaussianState {
    const common = {
      generation: this.generation,
      rng: this.rng.state(),
      mean: [...this.mean],
      sigma: this.sigma,
      pathSigma: [...this.pathSigma],
      samples: this.samples.map((x) => [...x]),
    };
    const c = this.covariance;
    if (c instanceof FullCovariance) return { ...common, kind: 'cmaes', pathC: [...this.pathC], covariance: c.rows() };
    if (c instanceof DiagonalCovariance) return { ...common, kind: 'sep-cmaes', pathC: [...this.pathC], variances: [...c.variances] };
    return { ...common, kind: 'es' };
  }

  /** x_k = m + σ C^½ z_k, z_k ~ N(0, I), k = 1..λ (38-40), each mirrored into [0, 1]^n; the genomes map them onto the bounds. */
  private sampleNextGeneration(): void {
    this.samples = this.samples.map(() => {
      const z = Array.from({ length: this.n }, () => this.rng.gaussian());
      const y = this.covariance.scale(z);
      return this.mean.map((m, i) => mirrorIntoUnit(m + this.sigma * y[i]!));
    });
    this.genomes = this.samples.map((x) => genesOfPoint(x, this.settings.bounds));
  }
}
