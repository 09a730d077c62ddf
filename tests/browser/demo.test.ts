/**
 * End-to-end tests of the live demo in Debian's Chromium (headless, software WebGL) against the
 * built app served by `vite preview`. They are never skipped in CI: without Chromium they fail.
 * They wait on the page's own state (`document.body.dataset`), never on fixed times, and use
 * `speed=skip` wherever playback itself is not under test, so that a busy machine only makes
 * them slower; every wait prints the page's state when it changes, so a slow run shows life.
 */
import { execFile } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync } from 'node:fs';
import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { BONE_NAMES, DEFAULT_BURST, KEY_POSES, MOTION_GENES, geneBounds, impulseGeneCount } from '../../src/core/body';
import { DEFAULT_SETTINGS, SCALAR_ENGINE, SIMD_ENGINE, evolutionSettings, parseRunFile } from '../../src/core/run';
import { STRATEGY_DESCRIPTIONS, createStrategy } from '../../src/core/search';
import { MALFORMED_RUN_FILES } from '../malformedRunFiles';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import type { Browser, Page } from 'playwright-core';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import type { Served } from '../../src/cli/browser';
import { chromiumAvailable, launch, openPage as open, servePreview, waitForPage } from '../../src/cli/browser';

const run = promisify(execFile);
let served: Served;
let browser: Browser;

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

interface Row {
  generation: number;
  best: number;
  replaced: number[];
  passed: number[];
  standing: number;
  /** Ψ of every skeleton, by index. */
  fitness: number[];
}

const rows = (page: Page) => page.evaluate(() => (window as unknown as { standup: { rows: () => Row[] } }).standup.rows());

/** The text of every cell of every row of Table 2, as the page shows it. */
const table2Cells = (page: Page) =>
  page.evaluate(() =>
    [...document.querySelectorAll('#table2 tbody tr')].map((tr) => [...tr.querySelectorAll('td')].map((td) => td.textContent ?? '')),
  );

/** Each number with its 64 bits in hex: equal strings mean bit-identical doubles. */
const bits = (values: readonly number[]) =>
  values.map((v) => `${v} = 0x${new BigUint64Array(new Float64Array([v]).buffer)[0]!.toString(16).padStart(16, '0')}`);

/** Simulated seconds played and the wall seconds they took. */
interface PlayedTime {
  readonly played: number;
  readonly wall: number;
  readonly count: number;
}

interface PlaybackMeter {
  /** At 1×: the frames of each playback that played time, the end excluded (the time stops there); count is frames. */
  readonly realTime: PlayedTime;
  /** Playbacks that began at 16×, their frames before the end, or the one frame of a playback played in one; count is playbacks. */
  readonly fast: PlayedTime;
  /** The run has ended (solved or at its limit). */
  readonly over: boolean;
}

const meterOf = (page: Page) => page.evaluate(() => (window as unknown as { playbackMeter: PlaybackMeter }).playbackMeter);
const rateOf = (t: PlayedTime) => (t.wall > 0 ? t.played / t.wall : 0);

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
function startPlaybackMeter(page: Page): Promise<void> {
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
function progress(text: string): void {
  const name = (expect.getState().currentTestName ?? '').replace(/^the live demo > /, '');
  process.stderr.write(`[browser] ${name.length > 48 ? `${name.slice(0, 47)}…` : name}: ${text}\n`);
}

/**
 * Waits for `condition` (an expression in the page) on the page's state, with no deadline of its
 * own beyond the test's (a busy machine is slow, not wrong); prints each new state it sees.
 */
async function waitFor(page: Page, condition: string): Promise<void> {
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
async function storedAutosaveLength(page: Page): Promise<number> {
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
async function savedRun(seed: number, population: number, generations: number, engine = 'auto'): Promise<string> {
  const out = join(mkdtempSync(join(tmpdir(), 'saved-')), 'run.json');
  const settings = ['--seed', String(seed), '--population', String(population), '--max-generations', String(generations)];
  await run('npx', ['tsx', 'src/cli/evolve.ts', ...settings, '--engine', engine, '--quiet', '--out', out]);
  return out;
}

const waitForGeneration = (page: Page, n: number) => waitFor(page, `Number(document.body.dataset.generation) >= ${n}`);

/** Opens a page, saying so. */
async function openPage(...args: Parameters<typeof open>) {
  progress(`opening ${args[1]}`);
  return open(...args);
}

/** Fraction of distinct colours in a screenshot: a blank canvas has one. */
async function canvasIsDrawn(page: Page): Promise<boolean> {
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
async function expectRowInView(page: Page): Promise<void> {
  await waitFor(page, 'window.standup.cameraSettled()');
  const points = (await page.evaluate('window.standup.seatAndTopInView()')) as [number, number][];
  expect(points.length).toBeGreaterThan(0);
  for (const [x, y] of points) {
    expect(Math.abs(x)).toBeLessThanOrEqual(1);
    expect(Math.abs(y)).toBeLessThanOrEqual(1);
  }
}

/** Balloons as `window.standup.balloonSkeletons()` gives them: 1-based skeletons, null for none. */
interface Marks {
  best: number | null;
  worst: number | null;
}

/**
 * Where a generation's balloons belong, from its Ψ by skeleton: over the best and the worst as
 * Table 2 ranks them (lowest Ψ first, ties to the lower number), no worst when all stand or all
 * score the same.
 */
function marksOf(fitness: readonly number[]): Marks {
  const order = fitness.map((_, i) => i).sort((a, b) => fitness[a]! - fitness[b]! || a - b);
  const best = order[0]!;
  const hideWorst = fitness.every((f) => f === 0) || fitness.every((f) => f === fitness[best]);
  return { best: best + 1, worst: hideWorst ? null : order[order.length - 1]! + 1 };
}

/**
 * Starts polling in the page, every 50 ms, for `condition`; resolves with the balloons read in
 * the same check, so that what is on screen cannot change between the two.
 */
function balloonsOnceInPage(page: Page, condition: string): Promise<Marks> {
  return page.evaluate(`new Promise((resolve) => {
    const check = () => (${condition} ? resolve(window.standup.balloonSkeletons()) : setTimeout(check, 50));
    check();
  })`) as Promise<Marks>;
}

describe('the live demo', { timeout: 900_000 }, () => {
  it.each([
    ['scalar', SCALAR_ENGINE],
    ['simd', SIMD_ENGINE],
  ] as const)(
    'runs the same evolution as `npm run evolve` on the %s build: every cell of Table 2 and every Ψ are equal; only that build is fetched',
    async (choice, build) => {
      // Seed 3 fills every kind of cell: standing 1, 3 and 4 of 4, lists of several, and empty lists (–).
      const query = { seed: 3, population: 4, gens: 3 };
      const dir = mkdtempSync(join(tmpdir(), 'demo-'));
      const out = join(dir, 'run.json');
      const cli = run('npx', [
        ...[
          'tsx',
          'src/cli/evolve.ts',
          '--seed',
          String(query.seed),
          '--population',
          String(query.population),
          '--max-generations',
          String(query.gens),
        ],
        ...['--engine', choice, '--out', out, '--quiet'],
      ]);
      const { page, errors, cspViolations, requests } = await openPage(
        browser,
        `${served.url}?seed=${query.seed}&population=${query.population}&max-generations=${query.gens}&speed=skip&engine=${choice}`,
      );
      await cli;
      const saved = JSON.parse(readFileSync(out, 'utf8'));
      expect(saved.engine).toBe(build);
      const expected = saved.history as Row[];
      expect(expected).toHaveLength(query.gens);
      await waitForGeneration(page, expected.length);
      expect(await page.evaluate(() => document.body.dataset.engine)).toBe(build);
      const got = await rows(page);
      expect(got.map(({ generation, best, replaced, passed, standing }) => ({ generation, best, replaced, passed, standing }))).toEqual(
        expected.map(({ generation, best, replaced, passed, standing }) => ({ generation, best, replaced, passed, standing })),
      );
      // Every skeleton's Ψ of every generation, bit for bit.
      expect(got.map((r) => bits(r.fitness))).toEqual(expected.map((r) => bits(r.fitness)));
      expect(expected.every((r) => r.fitness.length === query.population)).toBe(true);
      // What the reader sees: every cell of Table 2 (generation, best, replaced, passed, standing).
      const list = (indices: number[]) => indices.join(', ') || '–';
      expect(await table2Cells(page)).toEqual(
        expected.map((r) => [String(r.generation), String(r.best), list(r.replaced), list(r.passed), `${r.standing}/${query.population}`]),
      );
      // Each build is a chunk of its own, named after its package: the page fetched this one only.
      const engineChunks = requests
        .filter((url) => /\/assets\/rapier3d-[a-z-]+-[\w-]+\.js$/.test(url))
        .map((url) => url.replace(/^.*\/assets\/(rapier3d-[a-z-]+)-[\w-]+\.js$/, '$1'));
      expect(engineChunks.length).toBeGreaterThan(0);
      expect([...new Set(engineChunks)]).toEqual([build.replace(/^@dimforge\/(.*)@.*$/, '$1')]);
      expect(await canvasIsDrawn(page)).toBe(true);
      expect(errors).toEqual([]);
      expect(await cspViolations()).toEqual([]);
      await page.context().close();
    },
  );

  it('plays the intro and the motion, advances the generation counter, and puts the balloons over the best and worst', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=3&population=4&speed=4`);
    // From the first frame the page says what it does: starting the engine, then the intro.
    expect(await page.evaluate(() => document.body.dataset.state)).toBe('intro');
    expect(['loading', 'intro']).toContain(await page.evaluate(() => document.body.dataset.activity));
    expect(await page.locator('#status').textContent()).toMatch(/^(Starting the physics engine|Intro: every skeleton lies down)/);
    // Each wait is on the status the activity shows, read in the same check.
    await waitFor(
      page,
      "document.body.dataset.activity === 'simulating' && /^Simulating generation \\d+: \\d of \\d skeletons done/.test(document.querySelector('#status').textContent)",
    );
    await waitFor(
      page,
      "document.body.dataset.state === 'running' && /^Playing generation \\d+ back at 4×/.test(document.querySelector('#status').textContent)",
    );
    await waitForGeneration(page, 1);
    // Every step was shown, in order, whatever the polls above saw.
    const log = (await page.evaluate('window.standup.activityLog()')) as string[];
    expect(log.slice(0, 4)).toEqual(['loading', 'intro', 'simulating', 'playing']);
    // Pause, unless the run has stood meanwhile (4× is quick: a busy machine's poll may come late,
    // and the solved page disables the button): checked and clicked in one go in the page.
    await page.evaluate(() => {
      const pause = document.querySelector('#pause') as HTMLButtonElement;
      if (!pause.disabled) pause.click();
    });
    await waitFor(page, "['paused', 'solved'].includes(document.body.dataset.state)");
    // Read after a frame has been drawn since the pause, in one go: the balloons are placed when
    // a frame is drawn, over the skeletons they are set to.
    const state = (await page.evaluate(`new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => {
      const s = window.standup;
      resolve({ rows: s.rows(), balloons: s.balloons(), heads: s.heads(), marks: s.balloonSkeletons(), playing: s.playbackGeneration() });
    })))`)) as {
      rows: Row[];
      balloons: { best: number[] | null; worst: number[] | null };
      heads: number[][];
      marks: Marks;
      playing: number | null;
    };
    // The generation on screen: the one played back (its row follows at its end), else Table 2's last.
    if (state.playing === null) expect(state.marks.best).toBe(state.rows[state.rows.length - 1]!.best);
    else expect(state.playing).toBe(state.rows.length + 1);
    const bestHead = state.heads[state.marks.best! - 1]!;
    expect(state.balloons.best).not.toBeNull();
    expect(Math.abs(state.balloons.best![0]! - bestHead[0]!)).toBeLessThan(0.2);
    expect(state.balloons.best![1]!).toBeGreaterThan(bestHead[1]!);
    if (state.marks.worst !== null) {
      expect(Math.abs(state.balloons.worst![0]! - state.heads[state.marks.worst - 1]![0]!)).toBeLessThan(0.2);
    } else {
      // All stand (or all score the same): the worst means nothing, its balloon is hidden.
      expect(state.balloons.worst).toBeNull();
    }
    expect(await page.locator('#table2 tbody tr.current').count()).toBe(1);
    // Paused in a playback, the status counts the skeletons drawn standing; on a result, Table 2's.
    expect(await page.locator('#status').textContent()).toMatch(
      state.playing === null
        ? /\d+ of at most 50 generations done · \d+\/4 standing · seed 3/
        : /\d+ of at most 50 generations done · \d+\/4 standing as drawn · seed 3/,
    );
    mkdirSync('test-results', { recursive: true });
    await page.screenshot({ path: 'test-results/demo.png' });
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('puts the balloons over the best and worst of the generation on screen: in its playback and in a replay', async () => {
    // Seed 14, 4 skeletons (as `npm run evolve` gives it): generation 1's best is skeleton 4,
    // generation 2's skeleton 1, and generation 3 stands: a balloon of another generation shows.
    const { page, errors } = await openPage(browser, `${served.url}?seed=14&population=4&speed=1`, {
      // The clones label as each playback and replay showed it.
      initScript: `window.clonesSeen = {};
        const frame = () => {
          const label = document.querySelector('#clones-label');
          const replay = document.body.dataset.replay;
          const playing = replay !== undefined ? 'replay:' + replay : window.standup?.playbackGeneration();
          if (label && !label.hidden && playing != null) window.clonesSeen[playing] = label.textContent;
          requestAnimationFrame(frame);
        };
        requestAnimationFrame(frame);`,
    });
    progress('waiting for the playback of generation 2');
    const inPlayback = await balloonsOnceInPage(page, 'window.standup.playbackGeneration() === 2');
    await waitFor(page, "document.body.dataset.state === 'solved'");
    const table = (await rows(page)) as (Row & { fitness: number[] })[];
    expect(table).toHaveLength(3);
    const marks = table.map((r) => marksOf(r.fitness));
    expect(marks.map((m) => m.best)).toEqual(table.map((r) => r.best));
    expect(marks[1]).not.toEqual(marks[0]);
    expect(marks[0]).not.toEqual(marks[2]);
    // Generation 2's, while it played, before its Table 2 row was shown.
    expect(inPlayback).toEqual(marks[1]);
    const balloons = () => page.evaluate('window.standup.balloonSkeletons()') as Promise<Marks>;
    expect(await balloons()).toEqual(marks[2]);
    const solvedBanner = 'All 4 skeletons stand after 3 generations!';
    expect(await page.locator('#banner').textContent()).toBe(solvedBanner);
    // Replaying Table 2's row 1 after the run: generation 1's while it plays, the last one's after.
    // Its recording was kept as it played: the replay starts at once, nothing simulated again.
    const logBefore = ((await page.evaluate('window.standup.activityLog()')) as string[]).length;
    const inReplay = balloonsOnceInPage(page, "document.body.dataset.replay === '1'");
    await page.locator('#table2 tbody tr[data-generation="1"]').click();
    expect(await inReplay).toEqual(marks[0]);
    const logSince = ((await page.evaluate('window.standup.activityLog()')) as string[]).slice(logBefore);
    expect(logSince[0]).toBe('replaying');
    expect(logSince).not.toContain('replay-simulating');
    expect(await page.evaluate('window.standup.lastReplay()')).toEqual({
      generation: 1,
      skeleton: null,
      fitness: Object.fromEntries(table[0]!.fitness.map((f, i) => [i + 1, f])),
    });
    // The page says what the scene shows: the banner and the status give generation 1's end, not
    // the run's, and the playback time moves, named as the replay's.
    const standingAtEnd = table[0]!.fitness.filter((f) => f === 0).length;
    const replayed = () =>
      page.evaluate(() => ({
        banner: document.querySelector('#banner')!.textContent,
        bannerShown: !(document.querySelector('#banner') as HTMLElement).hidden,
        status: document.querySelector('#status')!.textContent,
        time: Number(document.body.dataset.playbackTime),
        of: document.body.dataset.playbackGeneration,
      }));
    await waitFor(page, "document.body.dataset.playbackGeneration === 'replay:1'");
    const first = await replayed();
    await waitFor(page, `Number(document.body.dataset.playbackTime) > ${first.time} || document.body.dataset.replay === undefined`);
    const later = await replayed();
    progress(`in the replay: "${first.banner}"; time ${first.time} then ${later.time} s`);
    expect(first.bannerShown).toBe(true);
    expect(first.banner).toBe(`Replaying generation 1 (${standingAtEnd} of 4 standing at its end)`);
    expect(first.status).toMatch(
      new RegExp(`^Replaying generation 1 · 3 of at most \\d+ generations done · ${standingAtEnd} of 4 standing at its end · seed 14$`),
    );
    expect(first.of).toBe('replay:1');
    expect(later.time).toBeGreaterThan(first.time);
    // A busy machine may have played the replay to its end meanwhile (it plays in real time):
    // stopped or ended, the run's own view comes back. Checked and clicked in one task of the page.
    const stopped = await page.evaluate(() => {
      const stop = document.querySelector('#stop-replay') as HTMLButtonElement;
      if (stop.hidden) return false;
      stop.click();
      return true;
    });
    progress(stopped ? 'replay stopped' : 'replay had ended on its own');
    await waitFor(page, "document.body.dataset.replay === undefined && document.body.dataset.activity === 'solved'");
    expect(await page.locator('#stop-replay').isHidden()).toBe(true);
    expect(await balloons()).toEqual(marks[2]);
    expect(await page.locator('#banner').textContent()).toBe(solvedBanner);
    expect(await page.locator('#status').textContent()).toMatch(/ · 4\/4 standing · /);
    // From the first stand (generation 1) the replaced are mutated copies of the stander, at
    // σ 0.3 × 0.15: the label says so while generation 2 plays, not in generation 1 (all random)
    // nor in the replay of generation 1.
    const stander = table[0]!.fitness.indexOf(0) + 1;
    expect(table[0]!.best).toBe(stander);
    const copies = table[0]!.replaced.length;
    expect(copies).toBeGreaterThanOrEqual(2);
    const seen = (await page.evaluate('window.clonesSeen')) as Record<string, string>;
    progress(`clones label: ${JSON.stringify(seen)}`);
    expect(seen['2']).toBe(`${copies} of 4 are mutated copies of generation 1's best (σ 0.045)`);
    expect(seen['1']).toBeUndefined();
    expect(seen['replay:1']).toBeUndefined();
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('steps to the end of a generation and stays on its result: the status counts what the scene shows standing', async () => {
    // Seed 14, 4 skeletons: 1 stands after generation 1, 3 after generation 2.
    // Paused in the first frame of generation 1's playback, by the page itself: a poll from here
    // may come after a quick playback's end.
    const { page, errors } = await openPage(browser, `${served.url}?seed=14&population=4&max-generations=3&speed=4`, {
      initScript: `const pauseOnPlay = () => {
          if (document.body.dataset.activity === 'playing') document.querySelector('#pause').click();
          else requestAnimationFrame(pauseOnPlay);
        };
        requestAnimationFrame(pauseOnPlay);`,
    });
    await waitFor(page, "document.body.dataset.state === 'paused'");
    expect(await page.locator('#status').textContent()).toMatch(/^Paused in the playback of generation 1 · /);
    expect(await page.evaluate(() => document.body.dataset.activity)).toBe('paused');
    for (const generation of [1, 2]) {
      await page.locator('#step').click();
      await waitFor(page, `/^Paused on the result of generation ${generation} /.test(document.querySelector('#status').textContent)`);
      // The next generation is simulated meanwhile; once it is, it still waits for Resume or Step.
      await waitFor(page, `window.standup.simulatedGeneration() >= ${generation + 1}`);
      const seen = (await page.evaluate(`new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve({
        status: document.querySelector('#status').textContent, standing: Number(document.body.dataset.standing),
        drawn: window.standup.drawnStanding(), playing: window.standup.playbackGeneration(), rows: window.standup.rows() }))))`)) as {
        status: string;
        standing: number;
        drawn: number;
        playing: number | null;
        rows: Row[];
      };
      progress(`after step ${generation}: ${seen.status}; ${seen.drawn} drawn standing`);
      const row = seen.rows[generation - 1]!;
      expect(seen.rows).toHaveLength(generation);
      expect(seen.status).toMatch(new RegExp(`^Paused on the result of generation ${generation} · .* ${row.standing}/4 standing`));
      expect(seen.standing).toBe(row.fitness.filter((f) => f === 0).length);
      expect(seen.drawn).toBe(seen.standing);
      expect(seen.playing).toBeNull();
    }
    // Paused by the page in generation 3's playback at a frame whose drawn pose differs from
    // generation 2's result: the status counts what is drawn, as the boxes show it.
    await page.evaluate(`(() => {
      const pauseWhenDrawnDiffers = () => {
        if (window.standup.playbackGeneration() === 3 && document.body.dataset.activity === 'playing'
          && window.standup.drawnStanding() !== Number(document.body.dataset.standing)) document.querySelector('#pause').click();
        else requestAnimationFrame(pauseWhenDrawnDiffers);
      };
      requestAnimationFrame(pauseWhenDrawnDiffers);
    })()`);
    await page.locator('#pause').click();
    await waitFor(page, "/^Paused in the playback of generation 3 · /.test(document.querySelector('#status').textContent)");
    const held = (await page.evaluate(`({ status: document.querySelector('#status').textContent, activity: document.body.dataset.activity,
      drawn: window.standup.drawnStanding(), standing: Number(document.body.dataset.standing) })`)) as {
      status: string;
      activity: string;
      drawn: number;
      standing: number;
    };
    progress(`paused in generation 3's playback: ${held.status}`);
    expect(held.drawn).not.toBe(held.standing);
    expect(held.status).toMatch(new RegExp(` · ${held.drawn}/4 standing as drawn · seed 14$`));
    expect(held.activity).toBe('paused');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('fast-forwards the stillness check with a label on the scene, the time shown simulated; the scene never moves', async () => {
    // On a phone, where the status wraps most: its lines are kept, and the messages and labels
    // sit over the scene, so the scene's top stays put whatever the text says.
    const { page, errors } = await openPage(browser, `${served.url}?seed=3&population=2&max-generations=1&speed=1`, {
      viewport: { width: 390, height: 844 },
      initScript: `window.watch = { sceneTops: [], statuses: [], label: '', playStart: null, playEnd: null, shownEnd: '' };
        const frame = () => {
          const w = window.watch;
          const canvas = document.querySelector('#scene canvas');
          const status = document.querySelector('#status')?.textContent ?? '';
          if (canvas && !['paused', 'solved'].includes(document.body.dataset.state)) {
            const top = canvas.getBoundingClientRect().top;
            if (!w.sceneTops.includes(top)) w.sceneTops.push(top);
            if (w.statuses.at(-1) !== status) w.statuses.push(status);
          }
          const label = document.querySelector('#stillness-label');
          if (label && !label.hidden) w.label = label.textContent;
          const playing = document.body.dataset.activity === 'playing';
          if (playing && w.playStart === null) w.playStart = performance.now();
          if (!playing && w.playStart !== null && w.playEnd === null) {
            w.playEnd = performance.now();
            w.shownEnd = document.querySelector('#playback-time').textContent;
          }
          requestAnimationFrame(frame);
        };
        requestAnimationFrame(frame);`,
    });
    await waitFor(page, "['paused', 'solved'].includes(document.body.dataset.state) && window.watch.playEnd !== null");
    const watch = (await page.evaluate('window.watch')) as {
      sceneTops: number[];
      statuses: string[];
      label: string;
      playStart: number;
      playEnd: number;
      shownEnd: string;
    };
    // The readout ends on the simulated time played: all of it, the still part included.
    const [shown, duration] = /^([\d.]+) of ([\d.]+) s$/.exec(watch.shownEnd)!.slice(1).map(Number) as [number, number];
    const wall = (watch.playEnd - watch.playStart) / 1000;
    progress(`${duration} simulated s played in ${wall.toFixed(1)} wall s; label "${watch.label}"; ${watch.statuses.length} statuses`);
    expect(shown).toBe(duration);
    expect(watch.label).toBe('5 s stillness check ▸▸ 8×');
    // In real time but for the 5 s of stillness, played at 8× (0.6 s): about 4.4 s less.
    expect(wall).toBeLessThan(duration - 3);
    expect(wall).toBeGreaterThan(duration - 5);
    expect(watch.statuses.length).toBeGreaterThanOrEqual(4);
    expect(watch.sceneTops).toHaveLength(1);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('replays a row in real time whatever the run’s speed, until it ends or is stopped', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=2&max-generations=1&speed=skip`);
    await waitFor(page, "['paused', 'solved'].includes(document.body.dataset.state)");
    const replay = async () => {
      await page.locator('#table2 tbody tr[data-generation="1"]').click();
      await waitFor(page, "document.body.dataset.replay === '1'");
    };
    await replay();
    const start = (await page.evaluate('performance.now()')) as number;
    // The Stop button stays put while the label and the banner come and go over the scene (shown
    // here by hand for a moment: the still part lasts well under a second of a replay).
    const stopBox = async () => page.locator('#stop-replay').boundingBox();
    const before = await stopBox();
    const toggle = (shown: boolean) =>
      page.evaluate((shown) => {
        for (const id of ['stillness-label', 'banner']) (document.getElementById(id) as HTMLElement).hidden = !shown;
      }, shown);
    await toggle(true);
    expect(await stopBox()).toEqual(before);
    await toggle(false);
    await waitFor(page, 'document.body.dataset.replay === undefined');
    const wall = ((await page.evaluate('performance.now()')) as number) - start;
    const readout = (await page.locator('#playback-time').textContent()) ?? '';
    const recorded = Number(/^replay [\d.]+ of ([\d.]+) s$/.exec(readout)?.[1]);
    progress(`a replay of ${recorded} simulated s took ${(wall / 1000).toFixed(1)} wall s at speed=skip`);
    // Real time, the stillness check at 8×, and a hold of 1 s at the end.
    expect(wall / 1000).toBeGreaterThan(recorded - 5);
    // Stopped: the run's view comes back at once.
    await replay();
    await page.locator('#stop-replay').click();
    expect(await page.evaluate(() => document.body.dataset.replay)).toBeUndefined();
    expect(await page.locator('#stop-replay').isHidden()).toBe(true);
    expect(await page.locator('#status').textContent()).not.toMatch(/^Replaying/);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('names an invalid URL setting, falls back to its default and keeps working', async () => {
    const { page } = await openPage(browser, `${served.url}?population=abc&sigma=-1&seed=4&max-generations=2&speed=skip&antialias=yes`);
    const messages = page.locator('#messages');
    await expect.poll(() => messages.textContent()).toMatch(/population: expected an integer, got "abc"; using the default 10/);
    expect(await messages.textContent()).toMatch(/sigma: must be between 0 and 1, got -1/);
    expect(await messages.textContent()).toMatch(/antialias: expected one of auto, on, off, got "yes"; using the default auto/);
    // auto: this Chromium draws WebGL with SwiftShader, so no multisampling.
    expect(await page.evaluate('window.standup.renderInfo().antialias')).toBe(false);
    const { page: forced } = await openPage(browser, `${served.url}?population=2&max-generations=1&speed=skip&antialias=on`);
    await waitFor(forced, "document.body.dataset.activity === 'simulating' || document.body.dataset.state !== 'intro'");
    expect(await forced.evaluate('window.standup.renderInfo().antialias')).toBe(true);
    await forced.context().close();
    await waitForGeneration(page, 1);
    expect(await page.locator('#table2 tbody tr').count()).toBeGreaterThan(0);
    // The field shows the value the run uses, and that value is not marked as wrong.
    expect(await page.locator('input[name=population]').inputValue()).toBe('10');
    expect(await page.locator('input[name=population]').getAttribute('aria-invalid')).toBeNull();
    await page.context().close();
  });

  it('replaces a killed or crashed worker and goes on with the same run, whatever the pool size', async () => {
    const query = 'seed=6&population=3&max-generations=3&speed=skip';
    // The reference runs on one worker, the killed run on a pool of two: the same Table 2.
    const { page: reference } = await openPage(browser, `${served.url}?${query}&workers=1`);
    await waitForGeneration(reference, 3);
    const expected = await rows(reference);
    await reference.context().close();

    const { page } = await openPage(browser, `${served.url}?${query}&workers=2`);
    await waitFor(page, "document.body.dataset.activity === 'simulating'");
    await page.evaluate(() => (window as unknown as { standup: { killWorker: () => void } }).standup.killWorker());
    await waitForGeneration(page, 1);
    await page.evaluate(() => (window as unknown as { standup: { crashWorker: () => void } }).standup.crashWorker());
    await waitForGeneration(page, 3);
    expect(
      await page.evaluate(() => (window as unknown as { standup: { workerRestarts: () => number } }).standup.workerRestarts()),
    ).toBeGreaterThanOrEqual(1);
    await expect.poll(() => page.locator('#messages').textContent()).toMatch(/physics worker/);
    expect(await rows(page)).toEqual(expected);
    await page.context().close();
  });

  it('replaces a worker whose engine fails to start; an engine that never starts stops the run with its message', async () => {
    const hooks = (page: Page) =>
      page.evaluate(() => (window as unknown as { standup: { workerRestarts: () => number } }).standup.workerRestarts());
    // The first worker's engine fails (the test hook): a new worker takes over and the run goes on.
    const { page: recovered, errors } = await openPage(
      browser,
      `${served.url}?seed=2&population=2&max-generations=1&speed=skip&workers=1&test-engine-failures=1`,
    );
    await waitForGeneration(recovered, 1);
    expect(await hooks(recovered)).toBe(1);
    expect(await recovered.locator('#messages').textContent()).toContain(
      'a physics worker could not start its engine: engine start failure simulated by a test hook; a new worker was started.',
    );
    expect(errors).toEqual([]);
    await recovered.context().close();
    // Three in a row: the pool gives up, and the page says why and stops.
    const { page } = await openPage(
      browser,
      `${served.url}?seed=2&population=2&max-generations=1&speed=skip&workers=1&test-engine-failures=3`,
    );
    await waitFor(page, "document.body.dataset.state === 'error'");
    expect(await page.locator('#messages').textContent()).toContain(
      'The run stopped: the physics engine could not start in 3 workers in a row',
    );
    expect(await page.locator('#status').textContent()).toMatch(/^Stopped by an error/);
    expect(await page.evaluate(() => document.body.dataset.generation)).toBe('0');
    await page.context().close();
  });

  it('downloads a picked skeleton and the best one as BVH and glTF that three reads back, showing progress meanwhile', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=3&max-generations=1&speed=skip`);
    await waitForGeneration(page, 1);
    // What the export panel shows while it works, recorded in the page: the re-simulation can
    // end between two checks from here.
    await page.evaluate(() => {
      const log: string[] = ((window as unknown as { exportLog: string[] }).exportLog = []);
      const note = () => {
        const bvh = document.querySelector('#download-bvh') as HTMLButtonElement;
        const glb = document.querySelector('#download-glb') as HTMLButtonElement;
        log.push(`${bvh.disabled && glb.disabled ? 'disabled' : 'enabled'}: ${document.querySelector('#export-progress')!.textContent}`);
      };
      new MutationObserver(note).observe(document.querySelector('#export')!, {
        attributes: true,
        subtree: true,
        childList: true,
        characterData: true,
      });
    });
    const [bvhDownload] = await Promise.all([page.waitForEvent('download'), page.locator('#download-bvh').click()]);
    expect(bvhDownload.suggestedFilename()).toMatch(/^standup-seed2-g1-skeleton\d-30fps\.bvh$/);
    await waitFor(page, "document.body.dataset.exporting === 'false'");
    expect(await page.locator('#download-bvh').isDisabled()).toBe(false);
    expect(await page.locator('#export-progress').textContent()).toMatch(
      /^Saved standup-seed2-g1-skeleton\d-30fps\.bvh: \d+ frames at 30 fps/,
    );
    // While the skeleton was simulated again, the buttons were off and the panel said so.
    const log = (await page.evaluate('window.exportLog')) as string[];
    expect(
      log.some((l) => /^disabled: Simulating skeleton \d of generation 1 again for standup-seed2-g1-skeleton\d-30fps\.bvh/.test(l)),
    ).toBe(true);
    const bvh = new BVHLoader().parse(readFileSync((await bvhDownload.path())!, 'utf8'));
    expect(bvh.skeleton.bones.filter((b) => (BONE_NAMES as readonly string[]).includes(b.name))).toHaveLength(20);
    expect(bvh.clip.duration).toBeGreaterThan(5);
    // The same skeleton with the still tail trimmed: the file ends 0.5 s after the last movement,
    // so about 4.5 s of the 5 s the rest rule waits through are gone.
    await page.locator('#export-trim').check();
    const [trimmedDownload] = await Promise.all([page.waitForEvent('download'), page.locator('#download-bvh').click()]);
    await waitFor(page, "document.body.dataset.exporting === 'false'");
    expect(await page.locator('#export-progress').textContent()).toMatch(
      /^Saved .*: \d+ frames at 30 fps, the still tail trimmed \(\d+ frames\)\.$/,
    );
    const trimmed = new BVHLoader().parse(readFileSync((await trimmedDownload.path())!, 'utf8'));
    expect(bvh.clip.duration - trimmed.clip.duration).toBeGreaterThan(4);
    await page.locator('#export-trim').uncheck();
    await page.evaluate(() => (window as unknown as { standup: { pick: (i: number) => void } }).standup.pick(2));
    expect(await page.locator('#export-target').textContent()).toMatch(/Skeleton 3/);
    await page.locator('#export-fps').selectOption('60');
    const [glbDownload] = await Promise.all([page.waitForEvent('download'), page.locator('#download-glb').click()]);
    expect(glbDownload.suggestedFilename()).toBe('standup-seed2-g1-skeleton3-60fps.glb');
    const bytes = readFileSync((await glbDownload.path())!);
    const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
    const gltf = await new Promise<GLTF>((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
    expect(gltf.animations).toHaveLength(1);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('autosaves every generation: a reload resumes at the same generation and ends as an uninterrupted run', async () => {
    const args = ['--seed', '4', '--population', '3', '--max-generations', '3', '--quiet'];
    const dir = mkdtempSync(join(tmpdir(), 'autosave-'));
    const out = join(dir, 'run.json');
    const cli = run('npx', ['tsx', 'src/cli/evolve.ts', ...args, '--out', out]);
    const { page, errors } = await openPage(browser, `${served.url}?seed=4&population=3&max-generations=3&speed=skip`);
    await waitForGeneration(page, 1);
    const before = await rows(page);
    const stats = (await page.evaluate('window.standup.autosave()')) as { backend: string; bytes: number };
    expect(stats.backend).toBe('indexeddb');
    expect(stats.bytes).toBeGreaterThan(1000);
    await page.reload();
    // Right after the reload, before any new generation: the saved Table 2 is back.
    await waitForGeneration(page, before.length);
    expect(await page.locator('#messages').textContent()).toContain('Resumed the autosaved run at generation');
    expect((await rows(page)).slice(0, before.length)).toEqual(before);
    await cli;
    const expected = JSON.parse(readFileSync(out, 'utf8')).history as Row[];
    await waitForGeneration(page, expected.length);
    expect((await rows(page)).map((r) => r.best)).toEqual(expected.map((r) => r.best));
    expect((await rows(page)).map((r) => r.replaced)).toEqual(expected.map((r) => r.replaced));
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('resumes an autosave an earlier version left in localStorage, on the scalar build, and moves it to IndexedDB', async () => {
    // An earlier version's run: made with the scalar build, its file without the engine field.
    const text = JSON.stringify({ ...JSON.parse(readFileSync(await savedRun(5, 3, 2, 'scalar'), 'utf8')), engine: undefined });
    const saved = parseRunFile(text);
    expect(text).not.toContain('"engine"');
    const context = await browser.newContext({ viewport: { width: 1400, height: 820 } });
    const page = await context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    // Same origin, before the app runs: what an earlier version's autosave left behind.
    await page.goto(`${served.url}favicon.svg`);
    await page.evaluate((t) => localStorage.setItem('standup-evolution:autosave', t), text);
    await page.goto(`${served.url}?seed=5&population=3&max-generations=2&speed=skip`);
    await waitFor(page, `document.querySelectorAll('#table2 tbody tr').length === ${saved.history.length}`);
    expect(await page.locator('#messages').textContent()).toContain(`Resumed the autosaved run at generation ${saved.history.length}`);
    expect(await page.evaluate(() => document.body.dataset.engine)).toBe(SCALAR_ENGINE);
    expect((await rows(page)).map((r) => r.best)).toEqual(saved.history.map((r) => r.best));
    expect((await rows(page)).map((r) => r.replaced)).toEqual(saved.history.map((r) => r.replaced));
    await page.evaluate('window.standup.autosave()');
    expect(await page.evaluate(() => localStorage.getItem('standup-evolution:autosave'))).toBeNull();
    expect(await storedAutosaveLength(page)).toBeGreaterThan(1000);
    expect(errors).toEqual([]);
    await context.close();
  });

  it('saves a run and loads it back; bad files name what is wrong and leave the run untouched; replays a generation and one skeleton', async () => {
    const { page } = await openPage(browser, `${served.url}?seed=6&population=3&max-generations=2&speed=skip`);
    await waitForGeneration(page, 2);
    const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#save-run').click()]);
    const text = readFileSync((await download.path())!, 'utf8');
    const saved = parseRunFile(text);
    expect(saved.history).toHaveLength(2);
    const table = await rows(page);
    for (const [k, { make, message }] of MALFORMED_RUN_FILES.entries()) {
      const name = `malformed-${k + 1}.json`;
      await page.setInputFiles('#load-run', { name, mimeType: 'application/json', buffer: Buffer.from(make(text)) });
      await expect.poll(() => page.locator('#messages').textContent()).toMatch(message);
      expect(await page.locator('#messages').textContent()).toContain(`${name} was not loaded`);
      expect(await rows(page)).toEqual(table);
    }
    // The still part played at its own pace, so that each replay lasts 5 s more than its motion.
    // A loaded run has no recordings: its replays are simulated again, a progress bar on the scene.
    const { page: fresh } = await openPage(browser, `${served.url}?speed=skip&skip-still=0`, {
      initScript: `window.progressSeen = [];
        const frame = () => {
          const bar = document.querySelector('#replay-progress');
          const text = bar && !bar.hidden ? bar.textContent.trim() : null;
          if (text && window.progressSeen.at(-1) !== text) window.progressSeen.push(text);
          requestAnimationFrame(frame);
        };
        requestAnimationFrame(frame);`,
    });
    await fresh.setInputFiles('#load-run', { name: 'run.json', mimeType: 'application/json', buffer: Buffer.from(text) });
    await waitFor(fresh, "document.querySelectorAll('#table2 tbody tr').length === 2 && document.body.dataset.state !== 'intro'");
    expect(await rows(fresh)).toEqual(table);
    // Continued from the file, not run again from generation 1 (which would give the same rows).
    expect(await fresh.locator('#messages').textContent()).toContain('Loaded run.json: generation 2, continuing.');
    expect(await fresh.locator('input[name=seed]').inputValue()).toBe('6');
    // Replay generation 1 of the loaded run: re-simulated and played back, then the poses return.
    // A replay plays in real time (seconds: long enough for every poll to see it); this test
    // stops each one in the same call that reads it, so that a slow machine cannot let it end
    // first; the replay test above plays one to its end.
    await fresh.locator('#table2 tbody tr[data-generation="1"]').click();
    await waitFor(fresh, "document.body.dataset.replay === '1'");
    // The re-simulation gives back every skeleton's Ψ of that generation, exactly.
    const readAndStop = () =>
      fresh.evaluate(() => {
        const playing = document.body.dataset.replay;
        const standup = (window as unknown as { standup: { lastReplay: () => unknown; shown: () => boolean[] } }).standup;
        const last = standup.lastReplay();
        const shown = standup.shown();
        (document.querySelector('#stop-replay') as HTMLButtonElement).click();
        return { playing, last, shown };
      });
    const first = await readAndStop();
    expect(first.playing).toBe('1');
    const progressSeen = (await fresh.evaluate('window.progressSeen')) as string[];
    expect(progressSeen.length).toBeGreaterThan(0);
    for (const text of progressSeen) expect(text).toMatch(/^Simulating generation 1 again for its replay: [0-2] of 3$/);
    expect(await fresh.locator('#replay-progress').isHidden()).toBe(true);
    expect(first.last).toEqual({
      generation: 1,
      skeleton: null,
      fitness: { 1: saved.history[0]!.fitness[0], 2: saved.history[0]!.fitness[1], 3: saved.history[0]!.fitness[2] },
    });
    await waitFor(fresh, 'document.body.dataset.replay === undefined');
    expect(await rows(fresh)).toEqual(table);
    // Skeleton 3 of that generation alone: the others are hidden while it plays.
    await fresh.evaluate(() => (window as unknown as { standup: { pick: (i: number) => void } }).standup.pick(2));
    await fresh.locator('#replay-skeleton').click();
    await waitFor(fresh, "document.body.dataset.replay === '1:3'");
    const alone = await readAndStop();
    expect(alone.playing).toBe('1:3');
    expect(alone.shown).toEqual([false, false, true]);
    expect(alone.last).toEqual({ generation: 1, skeleton: 2, fitness: { 3: saved.history[0]!.fitness[2] } });
    await waitFor(fresh, 'document.body.dataset.replay === undefined');
    expect(await fresh.evaluate(() => (window as unknown as { standup: { shown: () => boolean[] } }).standup.shown())).toEqual([
      true,
      true,
      true,
    ]);
    await page.context().close();
    await fresh.context().close();
  });

  it('replays and continues a loaded run on the build that made it; without SIMD it refuses a SIMD run before simulating', async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'engine-')), 'scalar.json');
    await run('npx', [
      'tsx',
      'src/cli/evolve.ts',
      '--seed',
      '7',
      '--population',
      '3',
      '--max-generations',
      '2',
      '--engine',
      'scalar',
      '--quiet',
      '--out',
      out,
    ]);
    const text = readFileSync(out, 'utf8');
    const saved = parseRunFile(text);
    expect(saved.engine).toBe(SCALAR_ENGINE);
    const chunk = (requests: string[]) => [
      ...new Set(requests.map((u) => /\/assets\/(rapier3d-[a-z-]+)-[\w-]+\.js$/.exec(u)?.[1]).filter(Boolean)),
    ];
    // New runs of this page take the SIMD build; the loaded run goes on, and replays, on its own.
    const simdPage = await openPage(browser, `${served.url}?speed=skip&population=2&max-generations=1&engine=simd`);
    await waitFor(simdPage.page, `document.body.dataset.engine === '${SIMD_ENGINE}'`);
    await simdPage.page.setInputFiles('#load-run', { name: 'scalar.json', mimeType: 'application/json', buffer: Buffer.from(text) });
    await waitFor(
      simdPage.page,
      `document.body.dataset.engine === '${SCALAR_ENGINE}' && document.querySelectorAll('#table2 tbody tr').length === 2`,
    );
    await simdPage.page.locator('#table2 tbody tr[data-generation="1"]').click();
    await waitFor(simdPage.page, 'document.body.dataset.replay === undefined && window.standup.lastReplay() !== null');
    const replayed = (await simdPage.page.evaluate('window.standup.lastReplay()')) as { fitness: Record<number, number> };
    // Re-simulated on the scalar build: every Ψ exactly as saved (the SIMD build gives others).
    expect(replayed.fitness).toEqual({ 1: saved.history[0]!.fitness[0], 2: saved.history[0]!.fitness[1], 3: saved.history[0]!.fitness[2] });
    expect(chunk(simdPage.requests)).toEqual(['rapier3d-simd-compat', 'rapier3d-compat']);
    expect(simdPage.errors).toEqual([]);
    // A browser without SIMD (the test hook): engine=simd falls back to the scalar build, saying so,
    // and a SIMD run is refused with a message before anything of it is simulated.
    const plain = await openPage(browser, `${served.url}?speed=skip&population=2&max-generations=1&engine=simd&test-no-simd=1`);
    await waitForGeneration(plain.page, 1);
    expect(await plain.page.evaluate(() => document.body.dataset.engine)).toBe(SCALAR_ENGINE);
    expect(await plain.page.locator('#messages').textContent()).toContain(
      'engine: the SIMD engine (@dimforge/rapier3d-simd-compat@0.20.0) needs WebAssembly SIMD',
    );
    const table = await rows(plain.page);
    const simdRun = JSON.stringify({ ...JSON.parse(text), engine: SIMD_ENGINE });
    await plain.page.setInputFiles('#load-run', { name: 'simd.json', mimeType: 'application/json', buffer: Buffer.from(simdRun) });
    await expect
      .poll(() => plain.page.locator('#messages').textContent())
      .toMatch(
        /simd\.json was not loaded: this run was made with @dimforge\/rapier3d-simd-compat@0\.20\.0, which needs WebAssembly SIMD, and this runtime has none/,
      );
    expect(await rows(plain.page)).toEqual(table);
    expect(chunk(plain.requests)).toEqual(['rapier3d-compat']);
    await simdPage.page.context().close();
    await plain.page.context().close();
  });

  it('lays the page out for a phone: the scene first, at full width, the panel below it, fallen skeletons in the picture', async () => {
    // Seed 2's first generation of 4 leaves skeletons fallen sideways past their boxes: on a
    // view this narrow, a framing of the seats alone left a head outside the picture.
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=4&max-generations=1&speed=skip`, {
      viewport: { width: 390, height: 844 },
      deviceScaleFactor: 2,
    });
    await waitForGeneration(page, 1);
    const boxes = await page.evaluate(() => {
      const rect = (selector: string) => document.querySelector(selector)!.getBoundingClientRect().toJSON() as DOMRect;
      return { scene: rect('#scene canvas'), panel: rect('#panel') };
    });
    expect(boxes.scene.width).toBeGreaterThan(380);
    expect(boxes.scene.height).toBeGreaterThanOrEqual(844 / 2);
    expect(boxes.panel.top).toBeGreaterThanOrEqual(boxes.scene.bottom);
    expect(boxes.panel.width).toBeGreaterThan(380);
    expect(await canvasIsDrawn(page)).toBe(true);
    await expectRowInView(page);
    // Table 2 is below the scene: a replay started from it brings the scene back into view.
    const row = page.locator('#table2 tbody tr[data-generation="1"]');
    await row.scrollIntoViewIfNeeded();
    const sceneTop = () => page.evaluate(() => document.querySelector('#scene')!.getBoundingClientRect().top);
    expect(await sceneTop()).toBeLessThan(-844 / 2);
    await row.click();
    await waitFor(page, "document.body.dataset.replay === '1'");
    expect(Math.abs(await sceneTop())).toBeLessThan(1);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('frames the row to fill the stage at every population and aspect: big skeletons, little empty ground, all inside', async () => {
    // Framed as laid out, before generation 1 is simulated: the framing is that of standing
    // skeletons from the start (it never frames lower than the head boxes and the balloons).
    const seen: string[] = [];
    for (const viewport of [
      { width: 390, height: 844 },
      { width: 1280, height: 800 },
      { width: 2560, height: 1080 },
    ]) {
      // 100 (a phone's 7 rows, a laptop's 5) is framed in the next test, which loads it anyway.
      for (const population of [2, 10, 13]) {
        const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=${population}&max-generations=1&speed=skip`, {
          viewport,
        });
        await waitFor(page, "document.body.dataset.activity === 'simulating'");
        const m = (await page.evaluate(`new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve({
          rows: window.standup.rowExtentsInView(), standing: window.standup.standingHeightsInView() }))))`)) as {
          rows: { bottom: number; top: number; left: number; right: number }[];
          standing: number[];
        };
        // Shares of the view (normalised device coordinates span 2).
        const width = Math.max(...m.rows.map((r) => (r.right - r.left) / 2));
        const height = (m.rows.at(-1)!.top - m.rows[0]!.bottom) / 2;
        const ground = (m.rows[0]!.bottom + 1) / 2;
        const tallest = Math.max(...m.standing);
        seen.push(
          `${population} at ${viewport.width}x${viewport.height}: ${m.rows.length} rows, standing ${(100 * tallest).toFixed(1)} %, ` +
            `width ${(100 * width).toFixed(0)} %, height ${(100 * height).toFixed(0)} %, ground in front ${(100 * ground).toFixed(1)} %`,
        );
        for (const r of m.rows) {
          expect(Math.min(r.left, r.bottom)).toBeGreaterThanOrEqual(-1);
          expect(Math.max(r.right, r.top)).toBeLessThanOrEqual(1);
        }
        expect(ground).toBeLessThanOrEqual(0.25);
        // The width binds (the row fills it), or the height does: then the boxes take most of it,
        // the rest being the balloons' room above and the numbers' below.
        expect(width >= 0.85 || height >= 0.6, seen.at(-1)).toBe(true);
        if (population === 10 && viewport.width === 1280) {
          expect(tallest).toBeGreaterThanOrEqual(0.22);
          expect(width).toBeGreaterThanOrEqual(0.9);
        }
        expect(errors).toEqual([]);
        await page.context().close();
      }
    }
    progress(seen.join('; '));
  });

  it('keeps rows of skeletons apart in the picture at the largest population, on a phone and a laptop; the chart a scroll away', async () => {
    for (const [population, viewport] of [
      [100, { width: 390, height: 844 }],
      [20, { width: 1280, height: 800 }],
    ] as const) {
      const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=${population}&max-generations=1&speed=skip`, {
        viewport,
      });
      // The row is laid out and framed before its first generation is simulated: no need to wait for it.
      await waitFor(page, "document.body.dataset.activity === 'simulating'");
      const seen = (await page.evaluate(`new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve({
        rows: window.standup.rowExtentsInView(),
        scene: document.querySelector('#scene canvas').getBoundingClientRect().height,
        chartBottom: document.querySelector('#chart-figure').getBoundingClientRect().bottom + scrollY }))))`)) as {
        rows: { bottom: number; top: number; left: number; right: number }[];
        scene: number;
        chartBottom: number;
      };
      progress(
        `${population} skeletons at ${viewport.width}x${viewport.height}: ${seen.rows.length} rows, ` +
          `gaps ${seen.rows
            .slice(1)
            .map((r, k) => (r.bottom - seen.rows[k]!.top).toFixed(3))
            .join(' ')}`,
      );
      expect(seen.rows.length).toBeGreaterThan(1);
      // Small on the screen, 100 skeletons are drawn at the smallest level of detail (596
      // triangles each, against the finest level's 2,916), and a click on one still picks it.
      // (20 on a laptop: the middle level.)
      expect(await page.evaluate('window.standup.renderInfo().skeletonsPerDetailLevel')).toEqual(
        population === 100 ? [0, 0, population] : [0, population, 0],
      );
      // (Seated and still while generation 1 simulates: a real click lands where it was read.)
      const target = population - 3;
      const at = (await page.evaluate(`window.standup.spineOnScreen(${target})`)) as { x: number; y: number };
      await page.mouse.click(at.x, at.y);
      expect(await page.locator('#skeleton-picker').inputValue()).toBe(String(target + 1));
      // Each row (its boxes and numbers) is above the one in front of it, all inside the frame;
      // the grid fills the view's width and leaves little ground in front (as the test before).
      for (const [k, row] of seen.rows.entries()) {
        expect(row.bottom).toBeGreaterThanOrEqual(-1);
        expect(row.top).toBeLessThanOrEqual(1);
        expect(row.left).toBeGreaterThanOrEqual(-1);
        expect(row.right).toBeLessThanOrEqual(1);
        if (k > 0) expect(row.bottom).toBeGreaterThan(seen.rows[k - 1]!.top);
      }
      expect(Math.max(...seen.rows.map((r) => (r.right - r.left) / 2))).toBeGreaterThanOrEqual(0.85);
      expect((seen.rows[0]!.bottom + 1) / 2).toBeLessThanOrEqual(0.25);
      expect(seen.scene).toBeGreaterThanOrEqual(viewport.height / 2);
      expect(seen.chartBottom).toBeLessThanOrEqual(2 * viewport.height);
      expect(errors).toEqual([]);
      await page.context().close();
    }
  });

  it('works from the keyboard: load a run, replay a Table 2 row, pick a skeleton from the list', async () => {
    const out = await savedRun(15, 3, 2);
    // The browser's own file chooser does not open for keyboard input in headless Chromium, so
    // the page's call that opens it is recorded instead; the file is then given to the input.
    const { page, errors } = await openPage(browser, `${served.url}?speed=2&population=2&max-generations=1`, {
      initScript: `window.pickersOpened = [];
        const showPicker = HTMLInputElement.prototype.showPicker;
        HTMLInputElement.prototype.showPicker = function () { window.pickersOpened.push(this.id); return showPicker.call(this); };`,
    });
    // Tab from the top of the page reaches the load button.
    let focused = '';
    for (let presses = 0; presses < 15 && focused !== 'load-run-button'; presses++) {
      await page.keyboard.press('Tab');
      focused = await page.evaluate(() => document.activeElement?.id ?? '');
    }
    expect(focused).toBe('load-run-button');
    await page.keyboard.press('Enter');
    expect(await page.evaluate('window.pickersOpened')).toEqual(['load-run']);
    await page.setInputFiles('#load-run', out);
    await waitFor(page, "document.querySelectorAll('#table2 tbody tr').length === 2 && document.body.dataset.state !== 'intro'");
    expect(await page.locator('#messages').textContent()).toContain('Loaded run.json: generation 2, continuing.');
    // A Table 2 row takes the focus and Enter replays its generation.
    const row = page.locator('#table2 tbody tr[data-generation="1"]');
    expect(await row.getAttribute('tabindex')).toBe('0');
    await row.focus();
    await page.keyboard.press('Enter');
    await waitFor(page, "document.body.dataset.replay === '1'");
    // The scene's Stop button ends it from the keyboard too.
    await page.locator('#stop-replay').focus();
    await page.keyboard.press('Enter');
    await waitFor(page, 'document.body.dataset.replay === undefined');
    // The skeleton list picks, as a click in the scene does.
    await page.locator('#skeleton-picker').selectOption('2');
    expect(await page.locator('#export-target').textContent()).toMatch(/^Skeleton 2 \(picked/);
    await page.locator('#replay-skeleton').focus();
    await page.keyboard.press('Enter');
    await waitFor(page, "document.body.dataset.replay === '1:2'");
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('applies playback speed live; refuses a bad run setting as typed; asks before a valid change drops the run', async () => {
    // In real time (the default speed): a generation plays for its simulated time, about 8.5 s
    // here. A small window draws faster frames in software WebGL, so 16× has more of them to show.
    const { page, errors } = await openPage(browser, `${served.url}?seed=11&population=3&max-generations=4&skip-still=0`, {
      viewport: { width: 800, height: 520 },
    });
    await startPlaybackMeter(page);
    const generation = () => page.evaluate(() => Number(document.body.dataset.generation));
    const autosaved = () => storedAutosaveLength(page);
    // A restart would show as a second start of the engine in the activity log.
    const starts = async () => ((await page.evaluate('window.standup.activityLog()')) as string[]).filter((k) => k === 'loading').length;
    // Speed: applied at once to what plays next, in the URL, and the run goes on with its autosave.
    await waitFor(page, 'window.playbackMeter.realTime.wall >= 1');
    await page.locator('#speed').selectOption('16');
    expect(new URL(page.url()).searchParams.get('speed')).toBe('16');
    await waitFor(page, 'window.playbackMeter.fast.count >= 1 || window.playbackMeter.over');
    const { realTime, fast } = await meterOf(page);
    progress(
      `playback: ${rateOf(realTime).toFixed(2)} simulated s per wall s at 1× (${realTime.count} frames), ` +
        `${rateOf(fast).toFixed(2)} at 16× (${fast.count} playbacks)`,
    );
    // 16× plays about 16 times as fast as 1×; a playback played in a single frame of 1.5 s (a
    // very busy machine) still shows over 5 times the rate.
    expect(realTime.wall).toBeGreaterThanOrEqual(1);
    expect(rateOf(realTime)).toBeGreaterThan(0.2);
    expect(fast.count).toBeGreaterThanOrEqual(1);
    expect(rateOf(fast)).toBeGreaterThan(3 * rateOf(realTime));
    await waitForGeneration(page, 1);
    const firstRow = (await rows(page))[0];
    expect(await autosaved()).toBeGreaterThan(1000);
    await page.locator('#speed').selectOption('skip');
    // The run ends (all stand, or the limit of 4): a restart would now be plain to see.
    await waitFor(page, "['paused', 'solved'].includes(document.body.dataset.state)");
    expect((await rows(page))[0]).toEqual(firstRow);
    expect(await starts()).toBe(1);
    const pausedAt = await generation();
    // A bad value: marked, the typed text stays, no dialog, nothing restarts.
    await page.locator('#run-section summary').click();
    await page.locator('input[name=population]').fill('abc');
    await page.locator('input[name=sigma]').fill('-1');
    await page.locator('#settings button[type=submit]').click();
    expect(await page.locator('input[name=population]').getAttribute('aria-invalid')).toBe('true');
    expect(await page.locator('input[name=sigma]').getAttribute('aria-invalid')).toBe('true');
    expect(await page.locator('input[name=seed]').getAttribute('aria-invalid')).toBeNull();
    expect(await page.locator('input[name=population]').inputValue()).toBe('abc');
    expect(await page.locator('#settings-problems').textContent()).toMatch(
      // The panel names each field as the page labels it.
      /Skeletons: expected an integer, got "abc".*σ \(fraction of range\): must be between 0 and 1, got -1/,
    );
    expect(await page.locator('#confirm-dialog').getAttribute('open')).toBeNull();
    expect(await generation()).toBe(pausedAt);
    expect(await starts()).toBe(1);
    expect(new URL(page.url()).searchParams.get('seed')).toBe('11');
    // A valid change asks first; keeping the current run changes nothing.
    await page.locator('input[name=population]').fill('3');
    await page.locator('input[name=sigma]').fill('0.3');
    await page.locator('input[name=seed]').fill('10');
    await page.locator('#settings button[type=submit]').click();
    expect(await page.locator('#confirm-dialog').getAttribute('open')).not.toBeNull();
    expect(await page.locator('#confirm-text').textContent()).toMatch(/^Changing seed starts a new run from generation 1/);
    await page.keyboard.press('Escape');
    expect(await page.locator('#confirm-dialog').getAttribute('open')).toBeNull();
    expect(await generation()).toBe(pausedAt);
    expect(await starts()).toBe(1);
    expect(await autosaved()).toBeGreaterThan(1000);
    // Confirmed: the new run starts, with the new seed in the URL.
    await page.locator('#settings button[type=submit]').click();
    await page.locator('#confirm-yes').click();
    await waitFor(page, `new URL(location.href).searchParams.get('seed') === '10' && Number(document.body.dataset.generation) >= 1`);
    expect(await starts()).toBe(2);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('serves the built page with a Content-Security-Policy that it runs under with no violation', async () => {
    const html = readFileSync('dist/index.html', 'utf8');
    const meta = /<meta http-equiv="Content-Security-Policy" content="([^"]+)"/.exec(html)?.[1]?.replaceAll('&#39;', "'");
    expect(meta).toMatch(/script-src 'self' 'wasm-unsafe-eval'/);
    expect(meta).not.toContain("'unsafe-eval'");
    expect(meta).not.toContain("'unsafe-inline'");
    expect(html).not.toMatch(/<script(?![^>]*\bsrc=)[^>]*>/);
    const { page, errors, cspViolations } = await openPage(browser, `${served.url}?seed=2&population=3&max-generations=1&speed=4`);
    await waitForGeneration(page, 1);
    // The chart, the dialogs and an export ran too.
    await page.locator('#help-open').click();
    await page.keyboard.press('Escape');
    await Promise.all([page.waitForEvent('download'), page.locator('#download-bvh').click()]);
    expect(await cspViolations()).toEqual([]);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('draws the chart crisp at pixel ratio 2, with an accessible name and its values as a table', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=3&max-generations=2&speed=skip`, {
      viewport: { width: 1280, height: 720 },
      deviceScaleFactor: 2,
    });
    expect(await page.locator('#chart-empty').isVisible()).toBe(true);
    expect(await page.locator('#table-empty').isVisible()).toBe(true);
    await waitForGeneration(page, 2);
    const chart = page.locator('#chart');
    expect(await chart.getAttribute('role')).toBe('img');
    expect(await chart.getAttribute('aria-label')).toMatch(/latest, generation 2: best Ψ/);
    const history = await rows(page);
    expect(await page.locator('#chart-table tbody tr').count()).toBe(history.length);
    expect(await page.locator('#chart-table tbody tr').first().locator('td').first().textContent()).toBe('1');
    expect(await page.locator('#chart-empty').isVisible()).toBe(false);
    expect(await page.locator('#table-empty').isVisible()).toBe(false);
    const canvas = await page.evaluate(() => {
      const c = document.querySelector('#chart canvas') as HTMLCanvasElement;
      return { width: c.width, cssWidth: c.getBoundingClientRect().width };
    });
    expect(canvas.width).toBe(Math.round(canvas.cssWidth * 2));
    await expectRowInView(page);
    // The help dialog opens from its button and closes with Escape.
    await page.locator('#help-open').click();
    expect(await page.locator('#help-dialog').getAttribute('open')).not.toBeNull();
    await page.keyboard.press('Escape');
    expect(await page.locator('#help-dialog').getAttribute('open')).toBeNull();
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('plays in slow motion: speed=0.25 from the URL says so and plays a quarter of real time; 0.5 from the toolbar', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=3&population=2&max-generations=1&speed=0.25&skip-still=0`);
    expect(await page.locator('#speed').inputValue()).toBe('0.25');
    await waitFor(page, "document.body.dataset.activity === 'playing'");
    expect(await page.locator('#status').textContent()).toMatch(/^Playing generation 1 back at 0\.25×/);
    // Simulated time shown against wall time, from a first reading to one 0.3 s later in simulated time.
    const reading = () => page.evaluate(() => ({ time: Number(document.body.dataset.playbackTime), wall: performance.now() / 1000 }));
    const first = await reading();
    await waitFor(page, `Number(document.body.dataset.playbackTime) >= ${first.time + 0.3}`);
    const second = await reading();
    const rate = (second.time - first.time) / (second.wall - first.wall);
    progress(`0.25×: ${rate.toFixed(3)} simulated s per wall s`);
    // Frames are drawn a few times a second in software WebGL: the readings fall between them.
    expect(rate).toBeLessThan(0.4);
    expect(rate).toBeGreaterThan(0);
    await page.locator('#speed').selectOption('0.5');
    expect(new URL(page.url()).searchParams.get('speed')).toBe('0.5');
    // The status of the generation playing says the new speed at once (it plays for about 35 s at 0.25×).
    expect(await page.locator('#status').textContent()).toMatch(/^Playing generation 1 back at 0\.5×/);
    expect(await page.locator('#messages').textContent()).not.toContain('speed:');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('zooms towards the point under the pointer, not the middle of the row', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=6&max-generations=1&speed=skip`, {
      viewport: { width: 1000, height: 700 },
    });
    await waitFor(page, "['paused', 'solved'].includes(document.body.dataset.state)");
    const canvas = page.locator('#scene canvas');
    const rect = (await canvas.boundingBox())!;
    type CameraState = { position: number[]; target: number[]; fov: number };
    const cameraState = () => page.evaluate('window.standup.camera()') as Promise<CameraState>;
    // Where a point of the scene is on the page, through the page's camera (its fov, looking at its target).
    const onScreen = (state: CameraState, point: number[]) => {
      const camera = new THREE.PerspectiveCamera(state.fov, rect.width / rect.height, 0.05, 300);
      camera.position.fromArray(state.position);
      camera.lookAt(new THREE.Vector3().fromArray(state.target));
      camera.updateMatrixWorld();
      const ndc = new THREE.Vector3().fromArray(point).project(camera);
      return { x: rect.x + ((ndc.x + 1) / 2) * rect.width, y: rect.y + ((1 - ndc.y) / 2) * rect.height };
    };
    const head = ((await page.evaluate('window.standup.heads()')) as number[][])[0]!;
    const before = await cameraState();
    const cursor = onScreen(before, head);
    // Skeleton 1 is well left of the middle: a zoom to the middle would push it out by a third.
    expect(rect.x + rect.width / 2 - cursor.x).toBeGreaterThan(rect.width / 5);
    await page.mouse.move(cursor.x, cursor.y);
    for (let k = 0; k < 5; k++) await page.mouse.wheel(0, -200);
    const distance = (s: CameraState) => Math.hypot(...s.position.map((p, i) => p - s.target[i]!));
    await waitFor(
      page,
      `(() => { const c = window.standup.camera(); return Math.hypot(...c.position.map((p, i) => p - c.target[i])) < ${0.8 * distance(before)}; })()`,
    );
    const after = await cameraState();
    const moved = onScreen(after, head);
    progress(
      `zoom ×${(distance(before) / distance(after)).toFixed(2)}: skeleton 1's head moved ${Math.hypot(moved.x - cursor.x, moved.y - cursor.y).toFixed(1)} px`,
    );
    expect(Math.hypot(moved.x - cursor.x, moved.y - cursor.y)).toBeLessThan(8);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('opens the help and the confirm dialogs at their top on a screen too short for them', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=2&max-generations=1&speed=skip`, {
      viewport: { width: 390, height: 240 },
    });
    await waitFor(page, "['paused', 'solved'].includes(document.body.dataset.state)");
    /** How far the dialog is scrolled, whether it must scroll at all, and its title's top against the dialog's. */
    const scrolled = (id: string) =>
      page.evaluate((id) => {
        const dialog = document.querySelector(`#${id}`)!;
        const title = dialog.querySelector('h2')!;
        return {
          open: dialog.hasAttribute('open'),
          scrollTop: dialog.scrollTop,
          overflows: dialog.scrollHeight > dialog.clientHeight + 10,
          titleBelowTop: title.getBoundingClientRect().top >= dialog.getBoundingClientRect().top,
        };
      }, id);
    await page.locator('#help-open').click();
    expect(await scrolled('help-dialog')).toEqual({ open: true, scrollTop: 0, overflows: true, titleBelowTop: true });
    // The focus is still on its Close button: Enter closes it.
    await page.keyboard.press('Enter');
    expect((await scrolled('help-dialog')).open).toBe(false);
    await page.locator('#run-section summary').click();
    await page.locator('input[name=seed]').fill('5');
    // The confirm dialog is short: it needs a shorter screen still to scroll.
    await page.setViewportSize({ width: 390, height: 150 });
    await page.locator('#settings button[type=submit]').click();
    expect(await scrolled('confirm-dialog')).toEqual({ open: true, scrollTop: 0, overflows: true, titleBelowTop: true });
    expect(await page.evaluate(() => document.activeElement?.id)).toBe('confirm-yes');
    await page.keyboard.press('Escape');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('frames a skeleton replayed alone, hides the others’ boxes and balloons, then goes back to the view it left', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=6&max-generations=1&speed=skip`, {
      viewport: { width: 1000, height: 900 },
    });
    await waitFor(page, "['paused', 'solved'].includes(document.body.dataset.state)");
    // The framed height eases to the final poses' for a moment after the run's end.
    await waitFor(page, 'window.standup.cameraSettled()');
    type CameraState = { position: number[]; target: number[] };
    const before = (await page.evaluate('window.standup.camera()')) as CameraState;
    const seat = ((await page.evaluate('window.standup.seats()')) as { x: number; z: number }[])[5]!;
    const distance = (s: CameraState) => Math.hypot(...s.position.map((p, i) => p - s.target[i]!));
    // In real time: the replay lasts about 9 s, long enough for the camera to ease to it.
    await page.locator('#speed').selectOption('1');
    await page.evaluate('window.standup.pick(5)');
    await page.locator('#replay-skeleton').click();
    await waitFor(page, "document.body.dataset.replay === '1:6'");
    // The run has ended (its generation limit): Resume is disabled and the status offers none.
    expect(await page.locator('#pause').isDisabled()).toBe(true);
    expect(await page.locator('#status').textContent()).toMatch(/^Replaying skeleton 6 of generation 1 alone · /);
    expect(await page.evaluate('window.standup.boxesDrawn()')).toEqual([false, false, false, false, false, true]);
    // The camera eases to skeleton 6: it frames it alone (its seat, its highest point and its
    // outermost bodies in the picture: the framing follows it where it falls), from closer than
    // the whole row's view, looking at its side of the row.
    await waitFor(
      page,
      `document.body.dataset.replay === undefined || (() => { const c = window.standup.camera();
        const inView = window.standup.seatAndTopInView().every(([x, y]) => Math.abs(x) <= 1 && Math.abs(y) <= 1);
        return inView && c.target[0] > ${(seat.x + before.target[0]!) / 2} && Math.hypot(...c.position.map((p, i) => p - c.target[i])) < ${0.8 * distance(before)}; })()`,
    );
    expect(await page.evaluate(() => document.body.dataset.replay)).toBe('1:6');
    // Drawn alone and from close up: at the fine level of detail, in the first instance of its
    // meshes; the canvas's pick at its spine (read in one task of the page, on the pose drawn)
    // still finds skeleton 6.
    const levels = () => page.evaluate('window.standup.renderInfo().skeletonsPerDetailLevel') as Promise<number[]>;
    expect(await levels()).toEqual([1, 0, 0]);
    expect(
      await page.evaluate('(() => { const at = window.standup.spineOnScreen(5); return window.standup.skeletonAt(at.x, at.y); })()'),
    ).toBe(5);
    const during = (await page.evaluate('window.standup.camera()')) as CameraState;
    progress(`whole row seen from ${distance(before).toFixed(2)} m, skeleton 6 alone from ${distance(during).toFixed(2)} m`);
    // Only skeleton 6's balloon, if it has one, is drawn.
    const balloons = (await page.evaluate('window.standup.balloons()')) as Record<'best' | 'worst', number[] | null>;
    const over = (await page.evaluate('window.standup.balloonSkeletons()')) as Record<'best' | 'worst', number | null>;
    for (const which of ['best', 'worst'] as const) if (over[which] !== 6) expect(balloons[which]).toBeNull();
    await page.locator('#stop-replay').click();
    await waitFor(page, 'document.body.dataset.replay === undefined');
    expect(await page.evaluate('window.standup.boxesDrawn()')).toEqual([true, true, true, true, true, true]);
    // The whole row again, each skeleton once, at one level or the other.
    await waitFor(page, `(() => { const l = window.standup.renderInfo().skeletonsPerDetailLevel; return l[0] + l[1] + l[2] === 6; })()`);
    // Back where it was, eased: looking at the middle of the row again (the eased move ends on it
    // exactly), from where Frame all puts the camera (the scene may have been resized meanwhile,
    // as the status re-wrapped, so the row was framed again before the replay began).
    await waitFor(page, `window.standup.camera().target.every((t, i) => Math.abs(t - ${JSON.stringify(before.target)}[i]) < 1e-9)`);
    const back = (await page.evaluate('window.standup.camera()')) as CameraState;
    await page.locator('#camera-frame').click();
    const framed = (await page.evaluate('window.standup.camera()')) as CameraState;
    for (const [i, p] of back.position.entries()) expect(p).toBeCloseTo(framed.position[i]!, 6);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('says a loaded solved run is solved, not continuing', async () => {
    // Seed 14 with 4 skeletons: all stand after 3 generations.
    const out = await savedRun(14, 4, 3);
    const saved = parseRunFile(readFileSync(out, 'utf8'));
    expect(saved.solved).toBe(true);
    const { page, errors } = await openPage(browser, `${served.url}?population=2&max-generations=1&speed=skip`);
    await waitFor(page, "['paused', 'solved'].includes(document.body.dataset.state)");
    await page.setInputFiles('#load-run', out);
    await waitFor(
      page,
      `document.querySelectorAll('#table2 tbody tr').length === ${saved.history.length} && document.body.dataset.state === 'solved'`,
    );
    const messages = await page.locator('#messages').textContent();
    expect(messages).toContain(`Loaded run.json: all 4 stand after ${saved.history.length} generations (solved).`);
    expect(messages).not.toContain('continuing');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('runs another optimiser from the URL: the panel shows it, a sentence says how Table 2 reads, the chart can show σ', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=3&population=3&max-generations=2&strategy=cmaes&speed=skip`);
    await waitForGeneration(page, 2);
    expect(await page.locator('select[name=strategy]').inputValue()).toBe('cmaes');
    expect(await page.locator('#table2-meaning').textContent()).toBe(STRATEGY_DESCRIPTIONS.cmaes.table2);
    // CMA-ES samples every skeleton anew: each row replaces all three and passes none.
    for (const row of await rows(page)) {
      expect([...row.replaced].sort()).toEqual([1, 2, 3]);
      expect(row.passed).toEqual([]);
    }
    // Its step size is in the chart's values and shown on request.
    const sigma = await page.locator('#chart-table tbody tr').first().locator('td').nth(4).textContent();
    expect(Number(sigma)).toBeGreaterThan(0);
    const shown = () =>
      page.evaluate(() => [...document.querySelectorAll('.u-legend .u-series')].map((e) => !e.classList.contains('u-off')));
    // uPlot places one element per axis it draws: generation, Ψ and standing, and σ with its series.
    const axes = () => page.locator('#chart .u-axis').count();
    expect((await shown()).at(-1)).toBe(false);
    expect(await axes()).toBe(3);
    await page.locator('#show-sigma').check();
    expect((await shown()).at(-1)).toBe(true);
    expect(await axes()).toBe(4);
    expect(errors).toEqual([]);
    await page.context().close();
  });
});

/**
 * The page shows what evolution decided (issue 16): the gene panel of the best skeleton, then of
 * a picked one, read against the genomes the run's seed gives (generation 1's genomes are the
 * strategy's first sample, which needs no physics).
 */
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
    const { page, errors } = await open(browser, `${served.url}?seed=${seed}&population=${population}&max-generations=1&speed=skip`);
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
    expect(first.timing).toMatch(
      /^Gathers from \d\.\d\d s over .* rises over \d\.\d\d s at \d+ %, (legs and trunk together|the trunk \d+ % of it (after|before) the legs)\.( Its stance put the weight over the toes, so both feet stand \d+\.\d cm further forward than their genes say\.)? Bursts: \d+ N s in all\.$/,
    );

    const other = best === 1 ? 2 : 1;
    await page.evaluate((k) => (window as unknown as { standup: { pick: (i: number) => void } }).standup.pick(k), other - 1);
    const picked = await page.evaluate(shown);
    expect(picked.target).toContain(`Skeleton ${other} of generation 1 (picked)`);
    expect(picked.values).toEqual(motionGenes(other - 1));
    expect(picked.values).not.toEqual(first.values);
    expect(errors).toEqual([]);
  });
});
