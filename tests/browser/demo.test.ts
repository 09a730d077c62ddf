/**
 * End-to-end tests of the live demo in Debian's Chromium (headless, software WebGL) against the
 * built app served by `vite preview`. They are never skipped in CI: without Chromium they fail.
 */
import { execFile } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync } from 'node:fs';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { BONE_NAMES } from '../../src/core/skeleton';
import { parseRunFile } from '../../src/core/runFile';
import { MALFORMED_RUN_FILES } from '../malformedRunFiles';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Served } from '../../src/cli/browser';
import { chromiumAvailable, launch, openPage, servePreview } from '../../src/cli/browser';

const run = promisify(execFile);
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

interface Row {
  generation: number;
  best: number;
  replaced: number[];
  passed: number[];
}

const rows = (page: Page) => page.evaluate(() => (window as unknown as { standup: { rows: () => Row[] } }).standup.rows());

async function waitForGeneration(page: Page, n: number, timeout = 90_000) {
  await page.waitForFunction((g) => Number(document.body.dataset.generation) >= g, n, { timeout });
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

describe('the live demo', () => {
  it('runs the same evolution as `npm run evolve`: Table 2 rows are equal', async () => {
    const query = { seed: 2, population: 4, gens: 3 };
    const dir = mkdtempSync(join(tmpdir(), 'demo-'));
    const out = join(dir, 'run.json');
    const cli = run('npx', ['tsx', 'src/cli/evolve.ts', '--seed', String(query.seed), '--population', String(query.population), '--max-generations', String(query.gens), '--out', out, '--quiet']);
    const { page, errors } = await openPage(browser, `${served.url}?seed=${query.seed}&population=${query.population}&max-generations=${query.gens}&speed=skip`);
    await cli;
    const expected = JSON.parse(readFileSync(out, 'utf8')).history as Row[];
    await waitForGeneration(page, expected.length);
    const got = await rows(page);
    expect(got.map(({ generation, best, replaced, passed }) => ({ generation, best, replaced, passed }))).toEqual(
      expected.map(({ generation, best, replaced, passed }) => ({ generation, best, replaced, passed })),
    );
    expect(await page.locator('#table2 tbody tr').count()).toBe(expected.length);
    expect(await canvasIsDrawn(page)).toBe(true);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('plays the intro and the motion, advances the generation counter, and puts the balloons over the best and worst', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=3&population=4&speed=16`);
    expect(await page.evaluate(() => document.body.dataset.state)).toBe('intro');
    await page.waitForFunction(() => document.body.dataset.state === 'running', null, { timeout: 30_000 });
    await waitForGeneration(page, 1);
    await page.locator('#pause').click();
    await page.waitForFunction(() => ['paused', 'solved'].includes(document.body.dataset.state!));
    const state = await page.evaluate(() => {
      const s = (window as unknown as { standup: { rows: () => Row[]; balloons: () => { best: number[] | null; worst: number[] | null }; heads: () => number[][] } }).standup;
      return { rows: s.rows(), balloons: s.balloons(), heads: s.heads() };
    });
    const last = state.rows[state.rows.length - 1]! as Row & { worst: number };
    const bestHead = state.heads[last.best - 1]!;
    const worstHead = state.heads[last.worst - 1]!;
    expect(state.balloons.best).not.toBeNull();
    expect(Math.abs(state.balloons.best![0]! - bestHead[0]!)).toBeLessThan(0.2);
    expect(state.balloons.best![1]!).toBeGreaterThan(bestHead[1]!);
    expect(Math.abs(state.balloons.worst![0]! - worstHead[0]!)).toBeLessThan(0.2);
    expect(await page.locator('#table2 tbody tr.current').count()).toBe(1);
    expect(await page.locator('#status').textContent()).toMatch(/Generation \d+ done · \d+\/4 standing/);
    mkdirSync('test-results', { recursive: true });
    await page.screenshot({ path: 'test-results/demo.png' });
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('names an invalid URL setting, falls back to its default and keeps working', async () => {
    const { page } = await openPage(browser, `${served.url}?population=abc&sigma=-1&seed=4&max-generations=2&speed=skip`);
    const messages = page.locator('#messages');
    await expect.poll(() => messages.textContent()).toMatch(/population: expected an integer, got "abc"; using the default 10/);
    expect(await messages.textContent()).toMatch(/sigma: must be between 0 and 1, got -1/);
    await waitForGeneration(page, 1);
    expect(await page.locator('#table2 tbody tr').count()).toBeGreaterThan(0);
    const population = await page.locator('input[name=population]').inputValue();
    expect(population).toBe('10');
    await page.context().close();
  });

  it('replaces a killed or crashed worker and goes on with the same run, whatever the pool size', async () => {
    const query = 'seed=5&population=3&max-generations=3&speed=skip';
    // The reference runs on one worker, the killed run on a pool of two: the same Table 2.
    const { page: reference } = await openPage(browser, `${served.url}?${query}&workers=1`);
    await waitForGeneration(reference, 3);
    const expected = await rows(reference);
    await reference.context().close();

    const { page } = await openPage(browser, `${served.url}?${query}&workers=2`);
    await page.waitForFunction(() => document.body.dataset.state === 'running');
    await page.evaluate(() => (window as unknown as { standup: { killWorker: () => void } }).standup.killWorker());
    await waitForGeneration(page, 1);
    await page.evaluate(() => (window as unknown as { standup: { crashWorker: () => void } }).standup.crashWorker());
    await waitForGeneration(page, 3);
    expect(await page.evaluate(() => (window as unknown as { standup: { workerRestarts: () => number } }).standup.workerRestarts())).toBeGreaterThanOrEqual(1);
    await expect.poll(() => page.locator('#messages').textContent()).toMatch(/physics worker/);
    expect(await rows(page)).toEqual(expected);
    await page.context().close();
  });

  it('replaces a worker whose engine fails to start; an engine that never starts stops the run with its message', async () => {
    const hooks = (page: Page) => page.evaluate(() => (window as unknown as { standup: { workerRestarts: () => number } }).standup.workerRestarts());
    // The first worker's engine fails (the test hook): a new worker takes over and the run goes on.
    const { page: recovered, errors } = await openPage(browser, `${served.url}?seed=2&population=2&max-generations=1&speed=skip&workers=1&test-engine-failures=1`);
    await waitForGeneration(recovered, 1);
    expect(await hooks(recovered)).toBe(1);
    expect(await recovered.locator('#messages').textContent()).toContain(
      'a physics worker could not start its engine: engine start failure simulated by a test hook; a new worker was started.',
    );
    expect(errors).toEqual([]);
    await recovered.context().close();
    // Three in a row: the pool gives up, and the page says why and stops.
    const { page } = await openPage(browser, `${served.url}?seed=2&population=2&max-generations=1&speed=skip&workers=1&test-engine-failures=3`);
    await page.waitForFunction(() => document.body.dataset.state === 'error');
    expect(await page.locator('#messages').textContent()).toContain('The run stopped: the physics engine could not start in 3 workers in a row');
    expect(await page.locator('#status').textContent()).toMatch(/stopped by an error/);
    expect(await page.evaluate(() => document.body.dataset.generation)).toBe('0');
    await page.context().close();
  });

  it('downloads a picked skeleton and the best one as BVH and glTF that three reads back', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=3&max-generations=1&speed=skip`);
    await waitForGeneration(page, 1);
    const [bvhDownload] = await Promise.all([page.waitForEvent('download'), page.locator('#download-bvh').click()]);
    expect(bvhDownload.suggestedFilename()).toMatch(/^standup-seed2-g1-skeleton\d\.bvh$/);
    const bvh = new BVHLoader().parse(readFileSync((await bvhDownload.path())!, 'utf8'));
    expect(bvh.skeleton.bones.filter((b) => (BONE_NAMES as readonly string[]).includes(b.name))).toHaveLength(20);
    expect(bvh.clip.duration).toBeGreaterThan(5);
    await page.evaluate(() => (window as unknown as { standup: { pick: (i: number) => void } }).standup.pick(2));
    expect(await page.locator('#export-target').textContent()).toMatch(/Skeleton 3/);
    const [glbDownload] = await Promise.all([page.waitForEvent('download'), page.locator('#download-glb').click()]);
    expect(glbDownload.suggestedFilename()).toBe('standup-seed2-g1-skeleton3.glb');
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
    await page.waitForFunction((n) => Number(document.body.dataset.generation) >= n, before.length);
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

  it('resumes an autosave an earlier version left in localStorage, and moves it to IndexedDB', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'legacy-'));
    const out = join(dir, 'run.json');
    await run('npx', ['tsx', 'src/cli/evolve.ts', '--seed', '5', '--population', '3', '--max-generations', '2', '--quiet', '--out', out]);
    const text = readFileSync(out, 'utf8');
    const saved = parseRunFile(text);
    const context = await browser.newContext({ viewport: { width: 1400, height: 820 } });
    const page = await context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    // Same origin, before the app runs: what an earlier version's autosave left behind.
    await page.goto(`${served.url}favicon.svg`);
    await page.evaluate((t) => localStorage.setItem('standup-evolution:autosave', t), text);
    await page.goto(`${served.url}?seed=5&population=3&max-generations=2&speed=skip`);
    await page.waitForFunction((n) => document.querySelectorAll('#table2 tbody tr').length === n, saved.history.length);
    expect(await page.locator('#messages').textContent()).toContain(`Resumed the autosaved run at generation ${saved.history.length}`);
    expect((await rows(page)).map((r) => r.best)).toEqual(saved.history.map((r) => r.best));
    expect((await rows(page)).map((r) => r.replaced)).toEqual(saved.history.map((r) => r.replaced));
    await page.evaluate('window.standup.autosave()');
    expect(await page.evaluate(() => localStorage.getItem('standup-evolution:autosave'))).toBeNull();
    const storedLength = await page.evaluate(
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
    expect(storedLength).toBeGreaterThan(1000);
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
    const { page: fresh } = await openPage(browser, `${served.url}?speed=skip`);
    await fresh.setInputFiles('#load-run', { name: 'run.json', mimeType: 'application/json', buffer: Buffer.from(text) });
    await fresh.waitForFunction(() => document.querySelectorAll('#table2 tbody tr').length === 2 && document.body.dataset.state !== 'intro');
    expect(await rows(fresh)).toEqual(table);
    // Continued from the file, not run again from generation 1 (which would give the same rows).
    expect(await fresh.locator('#messages').textContent()).toContain('Loaded run.json: generation 2, continuing.');
    expect(await fresh.locator('input[name=seed]').inputValue()).toBe('6');
    // Replay generation 1 of the loaded run: re-simulated and played back, then the poses return.
    await fresh.locator('#table2 tbody tr[data-generation="1"]').click();
    await fresh.waitForFunction(() => document.body.dataset.replay === '1', null, { timeout: 60_000 });
    // The re-simulation gives back every skeleton's Ψ of that generation, exactly.
    const lastReplay = () => fresh.evaluate(() => (window as unknown as { standup: { lastReplay: () => unknown } }).standup.lastReplay());
    expect(await lastReplay()).toEqual({ generation: 1, skeleton: null, fitness: { 1: saved.history[0]!.fitness[0], 2: saved.history[0]!.fitness[1], 3: saved.history[0]!.fitness[2] } });
    await fresh.waitForFunction(() => document.body.dataset.replay === undefined, null, { timeout: 60_000 });
    expect(await rows(fresh)).toEqual(table);
    // Skeleton 3 of that generation alone: the others are hidden while it plays.
    await fresh.evaluate(() => (window as unknown as { standup: { pick: (i: number) => void } }).standup.pick(2));
    await fresh.locator('#replay-skeleton').click();
    await fresh.waitForFunction(() => document.body.dataset.replay === '1:3', null, { timeout: 60_000 });
    expect(await fresh.evaluate(() => (window as unknown as { standup: { shown: () => boolean[] } }).standup.shown())).toEqual([false, false, true]);
    expect(await lastReplay()).toEqual({ generation: 1, skeleton: 2, fitness: { 3: saved.history[0]!.fitness[2] } });
    await fresh.waitForFunction(() => document.body.dataset.replay === undefined, null, { timeout: 60_000 });
    expect(await fresh.evaluate(() => (window as unknown as { standup: { shown: () => boolean[] } }).standup.shown())).toEqual([true, true, true]);
    await page.context().close();
    await fresh.context().close();
  });
});
