/**
 * What the browser test files share: one Chromium and one `vite preview` of the built app per
 * file (opened before its tests, closed after them), the page's state read through its
 * automation hooks, waits on that state that print what they see, and the helpers that read
 * Table 2, the balloons and the canvas. Three files, so that vitest can run them side by side.
 */
import { execFile } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import type { Browser, Page } from 'playwright-core';
import { afterAll, afterEach, beforeAll, expect } from 'vitest';
import type { Served } from '../../src/cli/browser';
import { chromiumAvailable, launch, openPage as open, servePreview, waitForPage } from '../../src/cli/browser';

export const run = promisify(execFile);
export let served: Served;
export let browser: Browser;

beforeAll(async () => {
  if (!chromiumAvailable()) throw new Error('Chromium is missing: install it with `apt-get install -y chromium` (see README)');
  served = await servePreview();
  browser = await launch();
});

// A failed test leaves its page open: close it, so that it does not keep drawing (and taking
// the CPU) while the next tests run.
afterEach(async () => {
  for (const context of browser?.contexts() ?? []) await context.close();
});

afterAll(async () => {
  await browser?.close();
  await served?.stop();
});

export interface Row {
  generation: number;
  best: number;
  replaced: number[];
  passed: number[];
  standing: number;
  /** Ψ of every skeleton, by index. */
  fitness: number[];
}

export const rows = (page: Page) => page.evaluate(() => (window as unknown as { standup: { rows: () => Row[] } }).standup.rows());

/** The text of every cell of every row of Table 2, as the page shows it. */
export const table2Cells = (page: Page) =>
  page.evaluate(() =>
    [...document.querySelectorAll('#table2 tbody tr')].map((tr) => [...tr.querySelectorAll('td')].map((td) => td.textContent ?? '')),
  );

/** Each number with its 64 bits in hex: equal strings mean bit-identical doubles. */
export const bits = (values: readonly number[]) =>
  values.map((v) => `${v} = 0x${new BigUint64Array(new Float64Array([v]).buffer)[0]!.toString(16).padStart(16, '0')}`);

/** Simulated seconds played and the wall seconds they took. */
export interface PlayedTime {
  readonly played: number;
  readonly wall: number;
  readonly count: number;
}

export interface PlaybackMeter {
  /** At 1×: the frames of each playback that played time, the end excluded (the time stops there); count is frames. */
  readonly realTime: PlayedTime;
  /** Playbacks that began at 16×, their frames before the end, or the one frame of a playback played in one; count is playbacks. */
  readonly fast: PlayedTime;
  /** The run has ended (solved or at its limit). */
  readonly over: boolean;
}

export const meterOf = (page: Page) => page.evaluate(() => (window as unknown as { playbackMeter: PlaybackMeter }).playbackMeter);
export const rateOf = (t: PlayedTime) => (t.wall > 0 ? t.played / t.wall : 0);

/**
 * Starts measuring in the page, every animation frame, how fast the playback's simulated time
 * (`dataset.playbackTime`) advances per wall second (`window.playbackMeter`). The page's clock
 * plays each frame the wall time since the last frame, at the speed set then
 * (src/app/playbackClock.ts); the meter's callback, requested after the page's own, runs in the
 * same frames just after it. A frame that plays nothing (a gap the page takes for a pause) does
 * not count, nor one that reaches a playback's end: the time stops there, so it plays less than
 * its wall time. At 16× a playback may begin and end within a frame or two, so it is measured
 * from its start (its first frame plays the wall time since the frame before); one played in a
 * single frame counts that frame, a lower bound of its rate.
 */
export function startPlaybackMeter(page: Page): Promise<void> {
  return page.evaluate(() => {
    const realTime = { played: 0, wall: 0, count: 0 };
    const fast = { played: 0, wall: 0, count: 0 };
    const meter = { realTime, fast, over: false };
    const sample = () => {
      const data = document.body.dataset;
      const end = Number(/ of ([\d.]+) s$/.exec(document.querySelector('#playback-time')?.textContent ?? '')?.[1]);
      const time = Number(data.playbackTime);
      const speed = (document.querySelector('#speed') as HTMLSelectElement).value;
      const atEnd = time >= end - 0.05;
      return { now: performance.now() / 1000, generation: data.playbackGeneration, time, atEnd, speed, state: data.state };
    };
    let last = sample();
    /** A playback that began at 16×: what its frames before the end played, and the time shown. */
    let fastPlayback: { generation: string; played: number; wall: number; time: number } | null = null;
    const frame = () => {
      const s = sample();
      if (s.generation !== undefined) {
        if (s.generation === last.generation && s.speed === '1' && last.speed === '1' && s.time > last.time && !s.atEnd) {
          realTime.played += s.time - last.time;
          realTime.wall += s.now - last.now;
          realTime.count++;
        }
        if (s.generation !== last.generation)
          fastPlayback = s.speed === '16' ? { generation: s.generation, played: 0, wall: 0, time: 0 } : null;
        if (fastPlayback?.generation === s.generation) {
          // Since the last frame: a new playback has played from 0, an old one from the time shown.
          const advanced = s.time - fastPlayback.time;
          const gap = s.now - last.now;
          if (advanced > 0 && !s.atEnd)
            Object.assign(fastPlayback, { played: fastPlayback.played + advanced, wall: fastPlayback.wall + gap });
          fastPlayback.time = s.time;
          if (s.atEnd) {
            // Played in a single frame: that frame, a lower bound of the rate.
            const single = fastPlayback.played === 0;
            fast.played += single ? advanced : fastPlayback.played;
            fast.wall += single ? gap : fastPlayback.wall;
            fast.count++;
            fastPlayback = null;
          }
        }
      }
      meter.over = s.state === 'solved' || s.state === 'paused';
      last = s;
      requestAnimationFrame(frame);
    };
    (window as unknown as { playbackMeter: unknown }).playbackMeter = meter;
    requestAnimationFrame(frame);
  });
}

/** Prints a line on stderr for the test in progress, so that a slow run shows where it is. */
export function progress(text: string): void {
  const name = (expect.getState().currentTestName ?? '').replace(/^[^>]*> /, '');
  process.stderr.write(`[browser] ${name.length > 48 ? `${name.slice(0, 47)}…` : name}: ${text}\n`);
}

/**
 * Waits for `condition` (an expression in the page) on the page's state, with no deadline of its
 * own beyond the test's (a busy machine is slow, not wrong); prints each new state it sees.
 */
export async function waitFor(page: Page, condition: string): Promise<void> {
  let last = '';
  await waitForPage(page, condition, {
    timeout: 600_000,
    onCheck: (state) => {
      const now = `${state.state}/${state.activity} generation ${state.generation}${state.replay ? ` replay ${state.replay}` : ''}`;
      if (now !== last) progress(`waiting for ${condition}; page: ${now}`);
      last = now;
    },
  });
}

/** Characters of the run autosaved in the page's IndexedDB (0: none), once pending writes are done. */
export async function storedAutosaveLength(page: Page): Promise<number> {
  await page.evaluate('window.standup.autosave()');
  return page.evaluate(
    () =>
      new Promise<number>((resolve, reject) => {
        const open = indexedDB.open('standup-evolution');
        open.onerror = () => reject(open.error);
        open.onsuccess = () => {
          const get = open.result.transaction('runs').objectStore('runs').get('autosave');
          get.onsuccess = () => resolve(typeof get.result === 'string' ? get.result.length : 0);
        };
      }),
  );
}

/** A run saved by `npm run evolve -- --out` (its path): what a reader would load. */
export async function savedRun(seed: number, population: number, generations: number, engine = 'auto'): Promise<string> {
  const out = join(mkdtempSync(join(tmpdir(), 'saved-')), 'run.json');
  const settings = ['--seed', String(seed), '--population', String(population), '--max-generations', String(generations)];
  await run('npx', ['tsx', 'src/cli/evolve.ts', ...settings, '--engine', engine, '--quiet', '--out', out]);
  return out;
}

export const waitForGeneration = (page: Page, n: number) => waitFor(page, `Number(document.body.dataset.generation) >= ${n}`);

/** Opens a page, saying so. */
export async function openPage(...args: Parameters<typeof open>) {
  progress(`opening ${args[1]}`);
  return open(...args);
}

/** Fraction of distinct colours in a screenshot: a blank canvas has one. */
export async function canvasIsDrawn(page: Page): Promise<boolean> {
  return page.evaluate(() => {
    const canvas = document.querySelector('#scene canvas') as HTMLCanvasElement;
    const probe = document.createElement('canvas');
    probe.width = 64;
    probe.height = 40;
    const ctx = probe.getContext('2d')!;
    ctx.drawImage(canvas, 0, 0, 64, 40);
    const data = ctx.getImageData(0, 0, 64, 40).data;
    const colours = new Set<number>();
    for (let i = 0; i < data.length; i += 4) colours.add((data[i]! << 16) | (data[i + 1]! << 8) | data[i + 2]!);
    return colours.size > 20;
  });
}

/**
 * Once the camera has settled on the poses shown, every skeleton's seat, its highest point and
 * its outermost bodies are inside the camera's frame.
 */
export async function expectRowInView(page: Page): Promise<void> {
  await waitFor(page, 'window.standup.cameraSettled()');
  const points = (await page.evaluate('window.standup.seatAndTopInView()')) as [number, number][];
  expect(points.length).toBeGreaterThan(0);
  for (const [x, y] of points) {
    expect(Math.abs(x)).toBeLessThanOrEqual(1);
    expect(Math.abs(y)).toBeLessThanOrEqual(1);
  }
}

/** Balloons as `window.standup.balloonSkeletons()` gives them: 1-based skeletons, null for none. */
export interface Marks {
  best: number | null;
  worst: number | null;
}

/**
 * Where a generation's balloons belong, from its Ψ by skeleton: over the best and the worst as
 * Table 2 ranks them (lowest Ψ first, ties to the lower number), no worst when all stand or all
 * score the same.
 */
export function marksOf(fitness: readonly number[]): Marks {
  const order = fitness.map((_, i) => i).sort((a, b) => fitness[a]! - fitness[b]! || a - b);
  const best = order[0]!;
  const hideWorst = fitness.every((f) => f === 0) || fitness.every((f) => f === fitness[best]);
  return { best: best + 1, worst: hideWorst ? null : order[order.length - 1]! + 1 };
}

/**
 * Starts polling in the page, every 50 ms, for `condition`; resolves with the balloons read in
 * the same check, so that what is on screen cannot change between the two.
 */
export function balloonsOnceInPage(page: Page, condition: string): Promise<Marks> {
  return page.evaluate(`new Promise((resolve) => {
    const check = () => (${condition} ? resolve(window.standup.balloonSkeletons()) : setTimeout(check, 50));
    check();
  })`) as Promise<Marks>;
}
