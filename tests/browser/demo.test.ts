/**
 * End-to-end tests of the live demo in Debian's Chromium (headless, software WebGL) against the
 * built app served by `vite preview`: the run itself (the same evolution as the command line,
 * playback, replays, workers; savedRuns.test.ts has exports, the autosave and saved runs). They are never skipped in CI:
 * without Chromium they fail. They wait on the page's own state (`document.body.dataset`),
 * never on fixed times, and use `speed=skip` wherever playback itself is not under test, so
 * that a busy machine only makes them slower; every wait prints the page's state when it
 * changes, so a slow run shows life. scene.test.ts has the scene, the layout and the controls.
 */
import { mkdirSync, mkdtempSync, readFileSync } from 'node:fs';
import { SCALAR_ENGINE, SIMD_ENGINE } from '../../src/core/run';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import {
  run,
  served,
  browser,
  rows,
  table2Cells,
  bits,
  progress,
  waitFor,
  waitForGeneration,
  openPage,
  canvasIsDrawn,
  marksOf,
  balloonsOnceInPage,
} from './harness';
import type { Row, Marks } from './harness';

describe('the live demo', { timeout: 900_000 }, () => {
  it.each([
    ['scalar', SCALAR_ENGINE, 'floor-sit'],
    ['simd', SIMD_ENGINE, 'floor-sit'],
    ['simd', SIMD_ENGINE, 'chair'],
  ] as const)(
    'runs the same evolution as `npm run evolve` on the %s build (%s), task %s: every cell of Table 2 and every Ψ are equal; only that build is fetched',
    async (choice, build, task) => {
      // Seed 17 fills every kind of cell: standing 1, 1 and 2 of 4, lists of several, and empty lists (–).
      const query = { seed: 17, population: 4, gens: 3 };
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
        ...['--engine', choice, '--task', task, '--out', out, '--quiet'],
      ]);
      const { page, errors, cspViolations, requests } = await openPage(
        browser,
        `${served.url}?seed=${query.seed}&population=${query.population}&max-generations=${query.gens}&speed=skip&engine=${choice}&task=${task}`,
      );
      await cli;
      const saved = JSON.parse(readFileSync(out, 'utf8'));
      expect(saved.engine).toBe(build);
      expect(saved.settings.task).toBe(task);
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
      // The chair's seats are drawn, one under each skeleton; the floor has none.
      expect(await page.evaluate('window.standup.seatProps()')).toBe(task === 'chair' ? query.population : 0);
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
    // Seed 17, 4 skeletons (as `npm run evolve` gives it, run format 8): one stands in generation 1
    // (its best, skeleton 2), generation 2's best is skeleton 1, and generation 3 stands: a
    // balloon of another generation shows.
    const { page, errors } = await openPage(browser, `${served.url}?seed=17&population=4&speed=1`, {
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
    expect(table.length).toBeGreaterThanOrEqual(3);
    const last = table.length - 1;
    const marks = table.map((r) => marksOf(r.fitness));
    expect(marks.map((m) => m.best)).toEqual(table.map((r) => r.best));
    expect(marks[1]).not.toEqual(marks[0]);
    expect(marks[0]).not.toEqual(marks[last]);
    // Generation 2's, while it played, before its Table 2 row was shown.
    expect(inPlayback).toEqual(marks[1]);
    const balloons = () => page.evaluate('window.standup.balloonSkeletons()') as Promise<Marks>;
    expect(await balloons()).toEqual(marks[last]);
    const solvedBanner = `All 4 skeletons stand after ${table.length} generations!`;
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
      new RegExp(
        `^Replaying generation 1 · ${table.length} of at most \\d+ generations done · ${standingAtEnd} of 4 standing at its end · seed 17$`,
      ),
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
    expect(await balloons()).toEqual(marks[last]);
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
    // Seed 17, 4 skeletons: 1 stands after generation 1 and after generation 2, 2 after generation 3.
    // Paused in the first frame of generation 1's playback, by the page itself: a poll from here
    // may come after a quick playback's end.
    const { page, errors } = await openPage(browser, `${served.url}?seed=17&population=4&max-generations=3&speed=4`, {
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
    expect(held.status).toMatch(new RegExp(` · ${held.drawn}/4 standing as drawn · seed 17$`));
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
    // Checked and clicked in one task of the page, just after the replay began (it lasts 5 s or
    // more): an actionability wait on a busy machine could otherwise outlast it.
    const clicked = await page.evaluate(() => {
      const stop = document.querySelector('#stop-replay') as HTMLButtonElement;
      if (stop.hidden || document.body.dataset.replay !== '1') return false;
      stop.click();
      return true;
    });
    expect(clicked).toBe(true);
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
});
