/**
 * End-to-end tests of the live demo's runs on disk, in Debian's Chromium (headless, software
 * WebGL) against the built app served by `vite preview`: exports (BVH, glTF), the autosave and
 * its resume, saved runs loaded back (bad files refused), and a loaded run replayed and continued
 * on the build that made it. As demo.test.ts (the run itself) they wait on the page's own state,
 * never on fixed times; a file of their own so that vitest runs them beside the other two.
 */
import { mkdtempSync, readFileSync } from 'node:fs';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { BONE_NAMES } from '../../src/core/body';
import { SCALAR_ENGINE, SIMD_ENGINE, parseRunFile } from '../../src/core/run';
import { MALFORMED_RUN_FILES } from '../malformedRunFiles';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { run, served, browser, rows, waitFor, storedAutosaveLength, savedRun, waitForGeneration, openPage } from './harness';
import type { Row } from './harness';

describe('the runs on disk', { timeout: 900_000 }, () => {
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
});
