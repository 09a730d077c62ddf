import { describe, expect, it } from 'vitest';
import { NodePoolEvaluator } from '../src/cli/nodePool';
import { burstForSettings, runEvolution } from '../src/core/run';
import { DEFAULT_SETTINGS } from '../src/core/settings';
import { InProcessEvaluator } from '../src/physics/inProcessEvaluator';

describe('the Node worker pool', () => {
  it('gives the same run, bit for bit, with 1 and with 3 workers', async () => {
    const settings = { ...DEFAULT_SETTINGS, seed: 6, populationSize: 4, maxGenerations: 2 };
    const setup = { burst: burstForSettings(settings), propagation: settings.propagation };
    const single = await runEvolution(settings, await InProcessEvaluator.create(setup.burst, setup.propagation));
    const pool = NodePoolEvaluator.create(3, setup);
    try {
      const pooled = await runEvolution(settings, pool);
      expect(pooled).toEqual(single);
    } finally {
      await pool.close();
    }
  });
});
