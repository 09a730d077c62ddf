/** Loading the engine (src/physics/rapier.ts), with the engine module replaced by a stand-in. */
import { describe, expect, it, vi } from 'vitest';

const init = vi.fn<() => Promise<void>>();
vi.mock('@dimforge/rapier3d-compat', () => ({ default: { init } }));

describe('loadRapier', () => {
  it('does not keep a failed start: the next call starts the engine again, and a started engine is kept', async () => {
    const { loadRapier } = await import('../src/physics/rapier');
    init.mockRejectedValueOnce(new Error('WebAssembly.instantiate(): out of memory'));
    await expect(loadRapier()).rejects.toThrow('out of memory');
    init.mockResolvedValue(undefined);
    const engine = await loadRapier();
    expect(await loadRapier()).toBe(engine);
    expect(init).toHaveBeenCalledTimes(2);
  });
});
