/** Loads the Rapier engine once; the same import works in Node, vitest and a module worker. */
import RAPIER from '@dimforge/rapier3d-compat';

export type Rapier = typeof RAPIER;

let ready: Promise<Rapier> | null = null;
let engineMemory: WebAssembly.Memory | null = null;

/**
 * The engine, initialised on the first call. A failed start is not kept: the next call tries
 * again (a pool replaces a worker whose engine failed; it must not inherit the failure).
 */
export function loadRapier(): Promise<Rapier> {
  ready ??= initCapturingMemory().catch((e: unknown) => {
    ready = null;
    throw e;
  });
  return ready;
}

/**
 * Size (bytes) of the engine's WebAssembly linear memory, the heap every world lives in; null
 * before the engine is loaded. It only grows (WASM memory never shrinks), so a long run whose
 * figure stays put allocates nothing it does not free.
 */
export function engineHeapBytes(): number | null {
  return engineMemory ? engineMemory.buffer.byteLength : null;
}

/**
 * rapier3d-compat keeps its WASM instance private: to watch its heap, `WebAssembly.instantiate`
 * is wrapped for the duration of `init()` only and the instance's exported memory kept.
 */
async function initCapturingMemory(): Promise<Rapier> {
  const original = WebAssembly.instantiate;
  const wrapped = async (...args: Parameters<typeof WebAssembly.instantiate>) => {
    const made = (await (original as (...a: unknown[]) => Promise<unknown>).apply(WebAssembly, args)) as
      | WebAssembly.Instance
      | WebAssembly.WebAssemblyInstantiatedSource;
    const instance = made instanceof WebAssembly.Instance ? made : made.instance;
    for (const value of Object.values(instance.exports)) if (value instanceof WebAssembly.Memory) engineMemory ??= value;
    return made;
  };
  (WebAssembly as { instantiate: unknown }).instantiate = wrapped;
  try {
    await RAPIER.init();
  } finally {
    (WebAssembly as { instantiate: unknown }).instantiate = original;
  }
  return RAPIER;
}
