/**
 * The page shows what evolution decided (issue 16): the gene panel of the best skeleton, then of
 * a picked one, read against the genomes the run's seed gives (generation 1's genomes are the
 * strategy's first sample, which needs no physics), in Debian's Chromium against the built app.
 */
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Served } from '../../src/cli/browser';
import { chromiumAvailable, launch, openPage, servePreview, waitForPage } from '../../src/cli/browser';
import { DEFAULT_BURST, KEY_POSES, MOTION_GENES, geneBounds, impulseGeneCount } from '../../src/core/body';
import { DEFAULT_SETTINGS, evolutionSettings } from '../../src/core/run';
import { createStrategy } from '../../src/core/search';

let served: Served;
let browser: Browser;

beforeAll(async () => {
  if (!chromiumAvailable()) throw new Error('Chromium is missing: install it with `apt-get install -y chromium` (see README)');
  served = await servePreview();
  browser = await launch();
});

afterAll(async () => {
  await browser?.close();
  await served?.stop();
});

interface Shown {
  target: string;
  figures: { caption: string; lines: number; heads: number }[];
  timing: string;
  values: number[];
  rows: number;
}

const shown = (): Shown => ({
  target: document.querySelector('#genes-target')!.textContent ?? '',
  figures: [...document.querySelectorAll('#key-poses figure')].map((f) => ({
    caption: f.querySelector('figcaption')!.textContent ?? '',
    lines: f.querySelectorAll('line:not(.ground)').length,
    heads: f.querySelectorAll('circle').length,
  })),
  timing: document.querySelector('#genes-timing')!.textContent ?? '',
  values: [...document.querySelectorAll<HTMLMeterElement>('#genes-table meter')].map((m) => m.value),
  rows: document.querySelectorAll('#genes-table tbody tr').length,
});

describe('what evolution decided', () => {
  it("shows the best skeleton's key poses and genes, then the picked one's, as its genome holds them", async () => {
    const population = 4;
    const seed = 5;
    const { page, errors } = await openPage(browser, `${served.url}?seed=${seed}&population=${population}&max-generations=1&speed=skip`);
    await waitForPage(page, `window.standup?.rows().length === 1 && document.querySelectorAll('#genes-table tbody tr').length > 0`, {
      timeout: 300_000,
    });
    const settings = { ...DEFAULT_SETTINGS, seed, populationSize: population };
    const genomes = createStrategy(evolutionSettings(settings, geneBounds(DEFAULT_BURST)), seed).ask();
    const motionGenes = (k: number) => genomes[k]!.slice(impulseGeneCount(DEFAULT_BURST));
    const best = (await page.evaluate(() => (window as unknown as { standup: { rows: () => { best: number }[] } }).standup.rows()))[0]!
      .best;

    const first = await page.evaluate(shown);
    expect(first.target).toContain(`Skeleton ${best} of generation 1 (the best)`);
    expect(first.figures.map((f) => f.caption.split(' ')[0])).toEqual([...KEY_POSES]);
    // Every bone a segment (19 of the 20: the root's bone is the pelvis the others hang from), and the head.
    for (const f of first.figures) {
      expect(f.lines).toBeGreaterThanOrEqual(15);
      expect(f.heads).toBe(1);
    }
    expect(first.rows).toBe(MOTION_GENES.length);
    expect(first.values).toEqual(motionGenes(best - 1));
    expect(first.timing).toMatch(/^Gathers from \d\.\d\d s over .* rises over \d\.\d\d s at \d+ %\. Bursts: \d+ N s in all\.$/);

    const other = best === 1 ? 2 : 1;
    await page.evaluate((k) => (window as unknown as { standup: { pick: (i: number) => void } }).standup.pick(k), other - 1);
    const picked = await page.evaluate(shown);
    expect(picked.target).toContain(`Skeleton ${other} of generation 1 (picked)`);
    expect(picked.values).toEqual(motionGenes(other - 1));
    expect(picked.values).not.toEqual(first.values);
    expect(errors).toEqual([]);
  });
});
