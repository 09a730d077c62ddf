/**
 * Loads a Rapier build once per thread, on first use: each build is a dynamic `import()`, so a
 * bundler splits it into a chunk of its own and a page downloads only the build it runs. The same
 * code works in Node, vitest and a module worker.
 */
import type RAPIER from '@dimforge/rapier3d-compat';
import type { EngineBuild } from '../core/run';
import { SCALAR_ENGINE, SIMD_ENGINE } from '../core/run';

/** The engine's API; the two builds have the same (their type declarations are the same files). */
export type Rapier = typeof RAPIER;

/** RawJointAxis.AngX, AngY, AngZ: a joint's angular axes as the raw joint set numbers them. */
export const ANG_AXES = [3, 4, 5] as const;

/** How each build is imported: the package of the name, at the version package.json pins. */
const IMPORTS: Record<EngineBuild, () => Promise<Rapier>> = {
  [SCALAR_ENGINE]: async () => (await import('@dimforge/rapier3d-compat')).default,
  // Its classes are other declarations of the same API: TypeScript sees them as other types.
  [SIMD_ENGINE]: async () => (await import('@dimforge/rapier3d-simd-compat')).default as unknown as Rapier,
};

const ready = new Map<EngineBuild, Promise<Rapier>>();
const engineMemory = new Map<EngineBuild, WebAssembly.Memory>();
/** Starts run one after another: the memory capture below wraps a global for one `init()` at a time. */
let starts: Promise<unknown> = Promise.resolve();

/**
 * The build's engine, initialised on the first call. A failed start is not kept: the next call
 * tries again (a pool replaces a worker whose engine failed; it must not inherit the failure).
 */
export function loadRapier(build: EngineBuild): Promise<Rapier> {
  let loading = ready.get(build);
  if (!loading) {
    loading = starts.then(() => initCapturingMemory(build));
    starts = loading.catch(() => undefined);
    ready.set(build, loading);
    const started = loading;
    started.catch(() => {
      if (ready.get(build) === started) ready.delete(build);
    });
  }
  return loading;
}

/**
 * Size (bytes) of a build's WebAssembly linear memory, the heap every world lives in; null
 * before the build is loaded. It only grows (WASM memory never shrinks), so a long run whose
 * figure stays put allocates nothing it does not free.
 */
export function engineHeapBytes(build: EngineBuild): number | null {
  return engineMemory.get(build)?.buffer.byteLength ?? null;
}

/**
 * rapier3d-compat keeps its WASM instance private: to watch its heap, `WebAssembly.instantiate`
 * is wrapped for the duration of `init()` only and the instance's exported memory kept.
 */
async function initCapturingMemory(build: EngineBuild): Promise<Rapier> {
  const rapier = await IMPORTS[build]();
  const original = WebAssembly.instantiate;
  const wrapped = async (...args: Parameters<typeof WebAssembly.instantiate>) => {
    const made = (await (original as (...a: unknown[]) => Promise<unknown>).apply(WebAssembly, args)) as
      | WebAssembly.Instance
      | WebAssembly.WebAssemblyInstantiatedSource;
    const instance = made instanceof WebAssembly.Instance ? made : made.instance;
    for (const value of Object.values(instance.exports)) {
      if (value instanceof WebAssembly.Memory && !engineMemory.has(build)) engineMemory.set(build, value);
    }
    return made;
  };
  (WebAssembly as { instantiate: unknown }).instantiate = wrapped;
  try {
    await rapier.init();
  } finally {
    (WebAssembly as { instantiate: unknown }).instantiate = original;
  }
  return rapier;
}
