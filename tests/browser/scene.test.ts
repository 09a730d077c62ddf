/**
 * End-to-end tests of the page in Debian's Chromium (headless, software WebGL), as demo.test.ts
 * (the run itself) but for the scene and the controls: the framing at every population and
 * aspect, the phone's layout, the keyboard, the speeds, the Content-Security-Policy, the chart,
 * the camera, the dialogs, a skeleton replayed alone, the optimiser setting and the gene panel.
 */
import { readFileSync } from 'node:fs';
import * as THREE from 'three';
import { DEFAULT_BURST, KEY_POSES, MOTION_GENES, geneBounds, impulseGeneCount } from '../../src/core/body';
import { DEFAULT_SETTINGS, evolutionSettings, parseRunFile } from '../../src/core/run';
import { STRATEGY_DESCRIPTIONS, createStrategy } from '../../src/core/search';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { openPage as open, waitForPage } from '../../src/cli/browser';
import {
  served,
  browser,
  rows,
  meterOf,
  rateOf,
  startPlaybackMeter,
  progress,
  waitFor,
  storedAutosaveLength,
  savedRun,
  waitForGeneration,
  openPage,
  canvasIsDrawn,
  expectRowInView,
} from './harness';

describe('the scene and the controls', { timeout: 900_000 }, () => {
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

  it('draws only when the picture changes: a finished run is drawn once, a pick, a zoom or a resize draws again', async () => {
    const { page, errors } = await openPage(browser, `${served.url}?seed=2&population=4&max-generations=1&speed=skip`, {
      viewport: { width: 1280, height: 800 },
    });
    await waitForGeneration(page, 1);
    await waitFor(page, "['limit', 'solved'].includes(document.body.dataset.activity) && window.standup.cameraSettled()");
    const framesDrawn = () => page.evaluate('window.standup.renderInfo().framesDrawn') as Promise<number>;
    const afterFrames = (n: number) =>
      page.evaluate(
        `new Promise((resolve) => { let left = ${n}; const next = () => (--left > 0 ? requestAnimationFrame(next) : resolve(window.standup.renderInfo().framesDrawn)); requestAnimationFrame(next); })`,
      ) as Promise<number>;
    // Still: 30 animation frames go by without a frame drawn (software WebGL drew each before).
    const still = await framesDrawn();
    expect(still).toBeGreaterThan(0);
    expect(await afterFrames(30)).toBe(still);
    expect(await canvasIsDrawn(page)).toBe(true);
    // A pick tints a skeleton: drawn again, then still.
    await page.evaluate(() => (window as unknown as { standup: { pick: (i: number) => void } }).standup.pick(1));
    const picked = await afterFrames(2);
    expect(picked).toBeGreaterThan(still);
    expect(await afterFrames(30)).toBe(picked);
    // Zooming moves the camera, a resize changes the canvas: each is drawn.
    const box = (await page.locator('#scene canvas').boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -200);
    await waitFor(page, `window.standup.renderInfo().framesDrawn > ${picked}`);
    await waitFor(page, 'window.standup.cameraSettled()');
    const zoomed = await afterFrames(2);
    await page.setViewportSize({ width: 1000, height: 700 });
    await waitFor(page, `window.standup.renderInfo().framesDrawn > ${zoomed}`);
    expect(await canvasIsDrawn(page)).toBe(true);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('frames the row to fill the stage at every population and aspect, laid out again on a resize as a page opened at that size', async () => {
    // Framed as laid out: each page is paused as generation 1 starts simulating, so that its
    // result is not shown while the framing is read (the framing is that of standing skeletons
    // from the start: it never frames lower than the head boxes and the balloons). One page a
    // population, resized from a phone to a laptop to a wide screen.
    type Reading = { sized: boolean; rows: { bottom: number; top: number; left: number; right: number }[]; standing: number[] };
    // Read once the canvas's drawing buffer matches its box on the page (a resize the page has
    // not handled yet would frame for the old shape), the camera has settled and two reads two
    // frames apart agree.
    const read = `new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => {
      const c = document.querySelector('#scene canvas');
      resolve({ sized: c.width === Math.round(c.clientWidth * devicePixelRatio) && c.height === Math.round(c.clientHeight * devicePixelRatio)
          && window.standup.cameraSettled(),
        rows: window.standup.rowExtentsInView(), standing: window.standup.standingHeightsInView() });
    })))`;
    const framing = async (page: Page): Promise<Reading> => {
      let m = (await page.evaluate(read)) as Reading;
      for (let tries = 0; tries < 40; tries++) {
        const again = (await page.evaluate(read)) as Reading;
        if (again.sized && JSON.stringify(again) === JSON.stringify(m)) break;
        m = again;
      }
      return m;
    };
    const held = async (population: number, viewport: { width: number; height: number }) => {
      const opened = await openPage(browser, `${served.url}?seed=2&population=${population}&max-generations=1&speed=skip`, { viewport });
      await waitFor(opened.page, "document.body.dataset.activity === 'simulating'");
      await opened.page.locator('#pause').click();
      await waitFor(opened.page, "document.body.dataset.state === 'paused'");
      return opened;
    };
    const viewports = [
      { width: 390, height: 844 },
      { width: 1280, height: 800 },
      { width: 2560, height: 1080 },
    ];
    const seen: string[] = [];
    const resized = new Map<string, Reading>();
    // 100 (a phone's 7 rows, a laptop's 5) is framed in the next test, which loads it anyway.
    for (const population of [2, 10, 13]) {
      const { page, errors } = await held(population, viewports[0]!);
      for (const viewport of viewports) {
        await page.setViewportSize(viewport);
        const m = await framing(page);
        resized.set(`${population} at ${viewport.width}x${viewport.height}`, m);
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
      }
      expect(errors).toEqual([]);
      await page.context().close();
    }
    progress(seen.join('; '));
    // 13 on a phone are three rows, on a laptop two: the resized page laid them out again, as a
    // page opened at the laptop's size does, and frames them the same.
    expect(resized.get('13 at 390x844')!.rows).toHaveLength(3);
    const { page, errors } = await held(13, viewports[1]!);
    const opened = await framing(page);
    const after = resized.get('13 at 1280x800')!;
    expect(after.rows).toHaveLength(opened.rows.length);
    after.rows.forEach((r, k) => {
      for (const side of ['bottom', 'top', 'left', 'right'] as const) expect(r[side]).toBeCloseTo(opened.rows[k]![side], 3);
    });
    expect(errors).toEqual([]);
    await page.context().close();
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
      await waitFor(page, 'window.standup.cameraSettled()');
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
    // Stopped, or ended on its own on a busy machine (it plays in real time): checked and
    // clicked in one task of the page; either way the row's view comes back.
    await page.evaluate(() => {
      const stop = document.querySelector('#stop-replay') as HTMLButtonElement;
      if (!stop.hidden) stop.click();
    });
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
    // Seed 11 with 4 skeletons: all stand after 2 generations.
    const out = await savedRun(11, 4, 3);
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
      /^Gathers from \d\.\d\d s over .* rises over \d\.\d\d s at \d+ %, (legs and trunk together|the trunk \d+ % of it (after|before) the legs), (both legs together|the (left|right) leg \d+ % of theirs after the other), the trunk leaning \d+° further at its middle\.( Its stance put the weight (over the toes|behind the ankles), so both feet stand \d+\.\d cm further (forward|back) than their genes say\.)? Bursts: \d+ N s in all\.$/,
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
