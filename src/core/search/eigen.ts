/**
 * Eigendecomposition of a real symmetric matrix by the cyclic Jacobi method (Golub and Van Loan,
 * Matrix Computations, section 8.5; the rotation formulas as in Numerical Recipes, section 11.1):
 * plane rotations zero the off-diagonal entries one pair (p, q) at a time, sweep after sweep,
 * until none is left. Slower than a tridiagonal QL for large n, but short, accurate to rounding
 * (the eigenvectors are orthogonal to machine precision) and fast enough for the 162 × 162
 * covariance of CMA-ES once per generation. Pure and deterministic: the same matrix gives the
 * same result bit for bit.
 */

/** A symmetric matrix's eigenvalues and eigenvectors: A = V diag(values) Vᵀ. */
export interface SymmetricEigen {
  /** The eigenvalues, in no particular order. */
  readonly values: Float64Array;
  /** Row-major n × n: column k (entries k, n + k, 2n + k, …) is the unit eigenvector of values[k]. */
  readonly vectors: Float64Array;
}

/** Sweeps before giving up; a symmetric matrix of order 121 to 162 needs about 10. */
const MAX_SWEEPS = 100;
/**
 * An off-diagonal entry with |a_pq| ≤ this · √|a_pp a_qq| is set to 0 instead of rotated: the
 * relative criterion of Demmel and Veselić ("Jacobi's method is more accurate than QR", 1992),
 * which keeps small eigenvalues accurate and ends the sweeps once only rounding noise is left
 * (an absolute test never ends on a cluster of equal eigenvalues, such as CMA-ES's C near I).
 */
const NEGLIGIBLE = Number.EPSILON;

/**
 * The eigenvalues and eigenvectors of the symmetric n × n matrix `matrix` (row-major; only
 * its symmetry is assumed, not checked: the upper triangle is what counts).
 */
export function symmetricEigen(matrix: ArrayLike<number>, n: number): SymmetricEigen {
  if (matrix.length !== n * n) throw new Error(`symmetricEigen: expected ${n * n} entries for order ${n}, got ${matrix.length}`);
  const a = Float64Array.from(matrix);
  for (let p = 0; p < n; p++) for (let q = p + 1; q < n; q++) a[q * n + p] = a[p * n + q]!;
  const v = new Float64Array(n * n);
  for (let i = 0; i < n; i++) v[i * n + i] = 1;
  for (let sweep = 0; sweep < MAX_SWEEPS; sweep++) {
    let offDiagonal = false;
    for (let p = 0; p < n && !offDiagonal; p++) for (let q = p + 1; q < n && !offDiagonal; q++) offDiagonal = a[p * n + q] !== 0;
    if (!offDiagonal) break;
    for (let p = 0; p < n; p++) {
      for (let q = p + 1; q < n; q++) {
        const apq = a[p * n + q]!;
        if (apq === 0) continue;
        const app = a[p * n + p]!;
        const aqq = a[q * n + q]!;
        if (Math.abs(apq) <= NEGLIGIBLE * Math.sqrt(Math.abs(app * aqq))) {
          a[p * n + q] = 0;
          a[q * n + p] = 0;
          continue;
        }
        // The rotation angle that zeroes a_pq: t = tan φ, the smaller root of t² + 2θt − 1 = 0.
        const theta = (aqq - app) / (2 * apq);
        const t = (theta >= 0 ? 1 : -1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        a[p * n + p] = app - t * apq;
        a[q * n + q] = aqq + t * apq;
        a[p * n + q] = 0;
        a[q * n + p] = 0;
        for (let r = 0; r < n; r++) {
          if (r !== p && r !== q) {
            const arp = a[r * n + p]!;
            const arq = a[r * n + q]!;
            const newRp = c * arp - s * arq;
            const newRq = s * arp + c * arq;
            a[r * n + p] = newRp;
            a[p * n + r] = newRp;
            a[r * n + q] = newRq;
            a[q * n + r] = newRq;
          }
          const vrp = v[r * n + p]!;
          const vrq = v[r * n + q]!;
          v[r * n + p] = c * vrp - s * vrq;
          v[r * n + q] = s * vrp + c * vrq;
        }
      }
    }
  }
  const values = new Float64Array(n);
  for (let i = 0; i < n; i++) values[i] = a[i * n + i]!;
  return { values, vectors: v };
}
