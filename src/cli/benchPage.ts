/**
 * `npm run bench:page [-- --population N] [-- --seconds S] [-- --json] [-- --engine auto|scalar|simd]`
 * Main-thread cost per frame of the live demo in headless Chromium: serves the built app, times
 * the simulation of generation 1 on the page's workers, lets the skeletons play back in real time
 * and reads Chrome's own counters (script and task time) over the window, with the frames drawn
 * in it; then what the page allocates over ALLOCATION_FRAMES animation frames of playback
 * (Chrome's sampling heap profiler, garbage included) and its heap growth over them. With
 * --memory-generations, a long run instead: the page's JS heap (after a forced garbage
 * collection), its DOM node count and its workers' Rapier WASM heaps, after generation 10 and at
 * the end. With --baseline REV|DIR, instead, the frame rate and main-thread cost of this build and
 * another (a built app's directory, or a git revision built into a temporary worktree) side by
 * side in one run, over rounds that alternate between the two. Both modes also measure a still
 * picture (a run ended, nothing moving): Chromium's CPU over the window and the frames drawn.
 */
import type { Browser, CDPSession, Page } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, symlinkSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { type Served, launch, servePreview, waitForPage } from './browser';
import type { OptionSpec } from './args';
import { ENGINE_OPTION, UsageError, describeOptions, parseArgs, parseEngineOption, runMain } from './args';

const EXTRA: OptionSpec[] = [
  { name: 'population', kind: 'value', value: 'integer 2..100', default: '10', description: 'skeletons on the page' },
  { name: 'seconds', kind: 'value', value: 'number', default: '6', description: 'measured window in seconds' },
  { name: 'json', kind: 'switch', description: 'print the figures as one JSON object' },
  { ...ENGINE_OPTION, description: `${ENGINE_OPTION.description} (the page's engine setting; auto asks the browser)` },
  {
    name: 'baseline',
    kind: 'value',
    value: 'REV|DIR',
    description: "instead, compare the frame rate with another build (a git revision, or a built app's directory) in one run",
  },
  {
    name: 'rounds',
    kind: 'value',
    value: 'integer 1..20',
    default: '2',
    description: 'with --baseline: measured windows for each build, alternating',
  },
  {
    name: 'memory-generations',
    kind: 'value',
    value: 'integer above 10',
    description: `instead, run ${'`'}${memoryQuery('N')}${'`'} for N generations at skip speed and report the page's and workers' memory growth from generation 10`,
  },
];
/** Animation frames over which allocations are sampled. */
const ALLOCATION_FRAMES = 600;
/** Mean bytes between two samples of the sampling heap profiler (Chrome's default is 32 KiB). */
const SAMPLING_INTERVAL_BYTES = 4096;
/** The name of the one function through which every animation-frame callback of the page runs. */
const FRAME_WRAPPER = '__benchAnimationFrames';

/**
 * Runs before the app: every requestAnimationFrame callback is queued and run by one named
 * function, so that the heap profile tells what the frame callbacks allocate (their subtree)
 * from what the rest of the page does (worker messages, Table 2, the autosave). The queue reuses
 * its two arrays: the wrapper itself allocates nothing per frame. The benchmark counts frames
 * with the original requestAnimationFrame (`__benchRawAnimationFrame`), outside the wrapper.
 */
const FRAME_WRAPPER_SCRIPT = `(() => {
  const raw = window.requestAnimationFrame.bind(window);
  let queue = [];
  let running = [];
  let nextId = 1;
  function ${FRAME_WRAPPER}(time) {
    const t = running; running = queue; queue = t;
    for (let i = 0; i < running.length; i++) running[i](time);
    running.length = 0;
  }
  window.__benchRawAnimationFrame = raw;
  window.requestAnimationFrame = (callback) => {
    if (queue.length === 0) raw(${FRAME_WRAPPER});
    queue.push(callback);
    return nextId++;
  };
})()`;

interface SamplingNode {
  readonly callFrame: { readonly functionName: string };
  readonly selfSize: number;
  readonly children: readonly SamplingNode[];
}

/** Bytes allocated in a profile's tree: all of it, and under the frame wrapper. */
function allocatedBytes(node: SamplingNode, inFrame = false): { total: number; frames: number } {
  const here = inFrame || node.callFrame.functionName === FRAME_WRAPPER;
  let total = node.selfSize;
  let frames = here ? node.selfSize : 0;
  for (const child of node.children) {
    const sub = allocatedBytes(child, here);
    total += sub.total;
    frames += sub.frames;
  }
  return { total, frames };
}

/**
 * What the page allocates over ALLOCATION_FRAMES frames of a generation's playback: bytes per
 * frame in the animation-frame callbacks (the render path) and on the whole main thread, and the
 * JS heap after a forced garbage collection, before and after. The playback is held paused
 * (every frame still interpolates and draws every skeleton's recorded motion and renders): at
 * software WebGL's few frames a second a generation would otherwise play out in a handful of
 * frames. The view is made small meanwhile, so that the frames come quicker; what a frame
 * allocates does not depend on its size.
 */
async function measureAllocations(page: Page, cdp: CDPSession) {
  const viewport = page.viewportSize();
  await waitForPage(page, "document.body.dataset.activity === 'playing'", { timeout: 900_000 });
  await page.click('#pause');
  // A paused playback is a still picture, drawn once: drawn every frame here, as when it moves.
  await page.evaluate('window.standup.drawEveryFrame(true)');
  await page.setViewportSize({ width: 560, height: 330 });
  const heapUsed = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    return ((await cdp.send('Runtime.getHeapUsage')) as { usedSize: number }).usedSize;
  };
  await cdp.send('HeapProfiler.enable');
  const heapBefore = await heapUsed();
  await cdp.send('HeapProfiler.startSampling', {
    samplingInterval: SAMPLING_INTERVAL_BYTES,
    includeObjectsCollectedByMajorGC: true,
    includeObjectsCollectedByMinorGC: true,
  });
  const playing = (await page.evaluate(`new Promise((resolve) => {
    let n = 0;
    let playing = 0;
    const tick = () => {
      // Paused in a playback (dataset.activity 'paused'): a generation's playback held and drawn.
      if (window.standup.playbackGeneration() !== null) playing++;
      if (++n < ${ALLOCATION_FRAMES}) window.__benchRawAnimationFrame(tick); else resolve(playing);
    };
    window.__benchRawAnimationFrame(tick);
  })`)) as number;
  const { profile } = (await cdp.send('HeapProfiler.stopSampling')) as { profile: { head: SamplingNode } };
  const heapAfter = await heapUsed();
  if (viewport) await page.setViewportSize(viewport);
  await page.evaluate('window.standup.drawEveryFrame(false)');
  await page.click('#pause');
  const bytes = allocatedBytes(profile.head);
  return {
    frames: ALLOCATION_FRAMES,
    framesDrawingPlayback: playing,
    frameCallbackBytesPerFrame: Math.round(bytes.frames / ALLOCATION_FRAMES),
    mainThreadBytesPerFrame: Math.round(bytes.total / ALLOCATION_FRAMES),
    heapGrowthKB: Number(((heapAfter - heapBefore) / 1024).toFixed(1)),
  };
}

const USAGE = `usage: npm run bench:page -- [options]   (run \`npm run build\` first)\n${describeOptions([], EXTRA)}`;

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), [], EXTRA);
  const population = Number(args.values.get('population') ?? 10);
  const seconds = Number(args.values.get('seconds') ?? 6);
  if (!Number.isInteger(population) || population < 2) throw new UsageError('--population: expected an integer of 2 or more');
  if (!(seconds > 0)) throw new UsageError('--seconds: expected a positive number');
  const memoryRaw = args.values.get('memory-generations');
  if (memoryRaw !== undefined) {
    const generations = Number(memoryRaw);
    if (!Number.isInteger(generations) || generations <= 10) throw new UsageError('--memory-generations: expected an integer above 10');
    return pageMemory(generations, args.switches.has('json'));
  }
  const engine = parseEngineOption(args.values.get('engine'));
  const baseline = args.values.get('baseline');
  if (baseline !== undefined) {
    const rounds = Number(args.values.get('rounds') ?? 2);
    if (!Number.isInteger(rounds) || rounds < 1 || rounds > 20) throw new UsageError('--rounds: expected an integer from 1 to 20');
    return compareBuilds(baseline, { population, seconds, rounds, engine, json: args.switches.has('json') });
  }
  if (args.values.has('rounds')) throw new UsageError('--rounds: only with --baseline');
  await withAppPage(
    `?population=${population}&seed=1&engine=${engine}`,
    { initScript: FRAME_WRAPPER_SCRIPT },
    async (page, _errors, app) => {
      // Generation 1's simulation on the page's workers: from the status saying so to its playback
      // (polled every 50 ms; 100 skeletons take a minute or more on two cores).
      await waitForPage(page, "document.body.dataset.activity === 'simulating'", { timeout: 900_000, interval: 50 });
      const simulating = performance.now();
      // Measure while skeletons move: wait for the first generation's playback to start.
      await waitForPage(page, "document.body.dataset.activity === 'playing'", { timeout: 900_000, interval: 50 });
      const simulationSeconds = (performance.now() - simulating) / 1000;
      const build = (await page.evaluate('document.body.dataset.engine')) as string;
      const cdp = await page.context().newCDPSession(page);
      await cdp.send('Performance.enable');
      const measured = await measureFrames(page, cdp, seconds);
      const renderInfo = await page.evaluate('window.standup.renderInfo()');
      const allocations = await measureAllocations(page, cdp);
      // The autosave of generation 1, once its playback has ended (the cost recurs every
      // generation, growing with the run).
      await waitForPage(page, 'Number(document.body.dataset.generation) >= 1', { timeout: 900_000 });
      const autosave = (await page.evaluate('window.standup.autosave()')) as {
        bytes: number;
        serializeMs: number;
        writeMs: number;
        backend: string;
      };
      const replayStart = await measureReplayStart(page);
      // This page's run goes on simulating: closed, so that the still picture is measured alone.
      await page.close();
      const still = await measureStill(app.browser, app.url, population, seconds);
      const { frames, scriptMsPerFrame: scriptMs, taskMsPerFrame: taskMs } = measured;
      const figures = {
        population,
        engine: build,
        generationSimulationSeconds: Number(simulationSeconds.toFixed(2)),
        frames,
        framesPerSecond: Number((frames / seconds).toFixed(1)),
        scriptMsPerFrame: Number(scriptMs.toFixed(2)),
        taskMsPerFrame: Number(taskMs.toFixed(2)),
        renderInfo,
        autosave,
        allocations,
        replayStart,
        still,
      };
      if (args.switches.has('json')) console.log(JSON.stringify(figures));
      else {
        console.log(`generation 1 of ${population} skeletons simulated in ${figures.generationSimulationSeconds} s on ${build}`);
        console.log(`${population} skeletons, ${frames} frames in ${seconds} s: ${figures.framesPerSecond} frames/s (software WebGL)`);
        console.log(
          `main-thread scripting: ${figures.scriptMsPerFrame} ms/frame; all main-thread tasks: ${figures.taskMsPerFrame} ms/frame`,
        );
        console.log(
          `autosave after generation 1: ${autosave.bytes} characters, serialised in ${autosave.serializeMs.toFixed(2)} ms on the main thread, ` +
            `committed to ${autosave.backend} ${autosave.writeMs.toFixed(0)} ms later (asynchronous: the wait includes the frames drawn meanwhile)`,
        );
        console.log(`draw calls per frame: ${JSON.stringify(renderInfo)}`);
        console.log(
          `replay of Table 2's row 1 starts ${replayStart.keptSeconds.toFixed(3)} s after the click from its kept recording ` +
            `(${replayStart.keptGenerations} generation(s), ${(replayStart.keptBytes / 1e6).toFixed(2)} MB kept), ` +
            `${replayStart.resimulatedSeconds.toFixed(2)} s when simulated again (${(replayStart.resimulatedSeconds / replayStart.keptSeconds).toFixed(0)} times longer)`,
        );
        console.log(
          `allocations over ${allocations.frames} frames (${allocations.framesDrawingPlayback} of them drawing a paused generation's playback): ` +
            `${allocations.frameCallbackBytesPerFrame} bytes/frame in the animation-frame callbacks, ` +
            `${allocations.mainThreadBytesPerFrame} bytes/frame on the whole main thread; JS heap after GC grew ${allocations.heapGrowthKB} KB`,
        );
        console.log(
          `a still picture (a run of ${population} ended, ${seconds} s): Chromium's CPU ${still.chromiumCores.toFixed(2)} cores, ` +
            `${still.framesDrawnPerSecond.toFixed(1)} frames drawn/s`,
        );
      }
    },
  );
});

/**
 * Wall seconds from a click on Table 2's row 1 to the first frame of its replay drawn (timed in
 * the page: the click, then the wait for the replay to play and for the next animation frame):
 * once from the recording the page kept as the generation played, once with the recordings
 * dropped (the test hook), so simulated again on the page's workers, side by side in one run.
 * Each replay is stopped at once.
 */
async function measureReplayStart(page: Page) {
  const clickAndTime = async () => {
    const seconds = (await page.evaluate(`new Promise((resolve) => {
      const started = performance.now();
      document.querySelector('#table2 tbody tr[data-generation="1"]').click();
      const wait = () => {
        if (document.body.dataset.replay === '1') requestAnimationFrame(() => resolve((performance.now() - started) / 1000));
        else setTimeout(wait, 5);
      };
      wait();
    })`)) as number;
    await page.locator('#stop-replay').click();
    await waitForPage(page, 'document.body.dataset.replay === undefined');
    return seconds;
  };
  const kept = (await page.evaluate('window.standup.recordings()')) as { generations: number[]; bytes: number };
  const keptSeconds = await clickAndTime();
  await page.evaluate('window.standup.forgetRecordings()');
  const resimulatedSeconds = await clickAndTime();
  return { keptSeconds, resimulatedSeconds, keptGenerations: kept.generations.length, keptBytes: kept.bytes };
}

/**
 * The long-run workload of the page: 2 skeletons, one replaced a generation, a small σ, and a
 * seed whose pair never stands within 1,000 generations (checked with `npm run evolve` and the
 * same settings), so every generation simulates one new skeleton.
 */
function memoryQuery(generations: string): string {
  return `?seed=5&population=2&replace=1&sigma=0.01&max-generations=${generations}&speed=skip`;
}

/** Serves the built app, opens `query` in headless Chromium, runs `use`, then closes both. */
async function withAppPage(
  query: string,
  options: { readonly initScript?: string },
  use: (page: Page, errors: string[], app: { readonly browser: Browser; readonly url: string }) => Promise<void>,
): Promise<void> {
  const served = await servePreview();
  const browser = await launch();
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 820 } });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    if (options.initScript) await page.addInitScript(options.initScript);
    await page.goto(`${served.url}${query}`);
    await use(page, errors, { browser, url: served.url });
  } finally {
    await browser.close();
    await served.stop();
  }
}

function pageMemory(generations: number, json: boolean): Promise<void> {
  return withAppPage(memoryQuery(String(generations)), {}, async (page, errors) => {
    const cdp = await page.context().newCDPSession(page);
    const sample = async () => {
      // Let the autosave in flight commit first: its run text is not memory the page keeps.
      await page.evaluate('window.standup.autosave()');
      await cdp.send('HeapProfiler.collectGarbage');
      const heap = (await cdp.send('Runtime.getHeapUsage')) as { usedSize: number };
      const dom = (await cdp.send('Memory.getDOMCounters')) as { nodes: number };
      const engine = (await page.evaluate('window.standup.engineHeapBytes()')) as (number | null)[];
      const generation = Number(await page.evaluate('document.body.dataset.generation'));
      return { generation, jsHeapMB: heap.usedSize / 1048576, domNodes: dom.nodes, engineMB: engine.map((b) => (b ?? 0) / 1048576) };
    };
    const hours = 3_600_000;
    await waitForPage(page, 'Number(document.body.dataset.generation) >= 10', { timeout: hours, interval: 200 });
    const atTen = await sample();
    await waitForPage(page, "document.body.dataset.state !== 'running'", { timeout: hours, interval: 1000 });
    const atEnd = await sample();
    if (atEnd.generation !== generations)
      throw new Error(`the page run stopped at generation ${atEnd.generation} (${errors.join('; ') || 'no page error'})`);
    const sum = (xs: number[]) => xs.reduce((a, b) => a + b, 0);
    const figures = {
      generations,
      jsHeapGrowthMB: Number((atEnd.jsHeapMB - atTen.jsHeapMB).toFixed(2)),
      engineGrowthMB: Number((sum(atEnd.engineMB) - sum(atTen.engineMB)).toFixed(2)),
      domNodesAdded: atEnd.domNodes - atTen.domNodes,
      atTen,
      atEnd,
    };
    if (json) console.log(JSON.stringify(figures));
    else {
      console.log(`page, ${generations} generations against ${atTen.generation}:`);
      console.log(`  main-thread JS heap: ${atTen.jsHeapMB.toFixed(1)} -> ${atEnd.jsHeapMB.toFixed(1)} MB (${figures.jsHeapGrowthMB} MB)`);
      console.log(
        `  workers' Rapier WASM heaps: ${atTen.engineMB.map((m) => m.toFixed(1)).join(' + ')} -> ${atEnd.engineMB.map((m) => m.toFixed(1)).join(' + ')} MB (${figures.engineGrowthMB} MB)`,
      );
      console.log(`  DOM nodes: ${atTen.domNodes} -> ${atEnd.domNodes} (Table 2 keeps one row per generation)`);
    }
  });
}

/** Frames drawn and Chrome's main-thread script and task time over a window of `seconds`. */
async function measureFrames(page: Page, cdp: CDPSession, seconds: number) {
  const metrics = async () => {
    const { metrics: list } = (await cdp.send('Performance.getMetrics')) as { metrics: { name: string; value: number }[] };
    return Object.fromEntries(list.map((m) => [m.name, m.value]));
  };
  const before = await metrics();
  // A string, not a function: tsx would wrap a function with helpers the page does not have.
  const frames = (await page.evaluate(`new Promise((resolve) => {
    let n = 0;
    const end = performance.now() + ${seconds * 1000};
    const tick = () => { n++; if (performance.now() < end) requestAnimationFrame(tick); else resolve(n); };
    requestAnimationFrame(tick);
  })`)) as number;
  const after = await metrics();
  return {
    frames,
    framesPerSecond: frames / seconds,
    scriptMsPerFrame: ((after.ScriptDuration! - before.ScriptDuration!) * 1000) / frames,
    taskMsPerFrame: ((after.TaskDuration! - before.TaskDuration!) * 1000) / frames,
  };
}

/** CPU seconds (user and system) the Chromium processes started by this process have used, from /proc (Linux); null elsewhere. */
function chromiumCpuSeconds(): number | null {
  if (!existsSync('/proc/self/stat')) return null;
  const parents = new Map<number, number>();
  const times = new Map<number, number>();
  for (const entry of readdirSync('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    try {
      // After the command's closing parenthesis: state, ppid, ..., utime (14th field), stime (15th).
      const fields = readFileSync(`/proc/${entry}/stat`, 'utf8').split(') ')[1]!.split(' ');
      parents.set(Number(entry), Number(fields[1]));
      times.set(Number(entry), Number(fields[11]) + Number(fields[12]));
    } catch {
      // The process ended while the table was read.
    }
  }
  const fromHere = (pid: number): boolean => {
    for (let p = parents.get(pid); p !== undefined && p > 1; p = parents.get(p)) if (p === process.pid) return true;
    return false;
  };
  let ticks = 0;
  for (const [pid, t] of times) if (fromHere(pid)) ticks += t;
  // Linux counts in clock ticks of 1/100 s (USER_HZ).
  return ticks / 100;
}

interface StillPicture {
  /** Chromium's CPU (all its processes) per wall second over the window; NaN where /proc is missing. */
  readonly chromiumCores: number;
  /** Frames the page drew per second over the window (the view draws on change; NaN for a build without the counter). */
  readonly framesDrawnPerSecond: number;
}

/**
 * Chromium's CPU while the page shows a still picture: a run of `population` ended after one
 * generation at skip speed, the camera settled, nothing moving, over `seconds`. What a page left
 * open in a class costs the machine (before 2026-12-25 it drew 60 frames a second regardless).
 */
async function measureStill(browser: Browser, url: string, population: number, seconds: number): Promise<StillPicture> {
  const context = await browser.newContext({ viewport: { width: 1400, height: 820 } });
  try {
    const page = await context.newPage();
    await page.goto(`${url}?population=${population}&seed=1&max-generations=1&speed=skip`);
    await waitForPage(page, "['limit', 'solved'].includes(document.body.dataset.activity)", { timeout: 900_000, interval: 100 });
    await waitForPage(page, 'window.standup.cameraSettled()', { timeout: 60_000, interval: 100 });
    const drawn = () => page.evaluate('window.standup.renderInfo().framesDrawn ?? NaN') as Promise<number>;
    const framesBefore = await drawn();
    const cpuBefore = chromiumCpuSeconds();
    const start = performance.now();
    await new Promise((resolve) => setTimeout(resolve, seconds * 1000));
    const wall = (performance.now() - start) / 1000;
    const cpuAfter = chromiumCpuSeconds();
    return {
      chromiumCores: cpuBefore === null || cpuAfter === null ? Number.NaN : (cpuAfter - cpuBefore) / wall,
      framesDrawnPerSecond: ((await drawn()) - framesBefore) / wall,
    };
  } finally {
    await context.close();
  }
}

/**
 * The directory of a built app for --baseline: DIR itself when it holds one, otherwise the git
 * revision REV checked out into a temporary worktree and built there with this checkout's
 * node_modules (the same toolchain). Returns the directory and a clean-up.
 */
function baselineBuild(spec: string): { dir: string; label: string; cleanUp: () => void } {
  if (existsSync(join(spec, 'index.html'))) return { dir: spec, label: spec, cleanUp: () => {} };
  const git = (...a: string[]) => execFileSync('git', a, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] }).trim();
  let commit: string;
  try {
    commit = git('rev-parse', '--verify', `${spec}^{commit}`);
  } catch {
    throw new UsageError(`--baseline: ${spec} is neither a built app's directory (no index.html) nor a git revision`);
  }
  const tree = mkdtempSync(join(tmpdir(), 'standup-baseline-'));
  const cleanUp = () => {
    try {
      git('worktree', 'remove', '--force', tree);
    } catch {
      rmSync(tree, { recursive: true, force: true });
    }
  };
  try {
    git('worktree', 'add', '--detach', tree, commit);
    symlinkSync(resolve('node_modules'), join(tree, 'node_modules'), 'dir');
    console.error(`building ${spec} (${commit.slice(0, 10)}) in ${tree}`);
    execFileSync(process.execPath, [resolve('node_modules/vite/bin/vite.js'), 'build', '--logLevel', 'error'], {
      cwd: tree,
      stdio: 'inherit',
    });
  } catch (e) {
    cleanUp();
    throw e;
  }
  return { dir: join(tree, 'dist'), label: `${spec} (${commit.slice(0, 10)})`, cleanUp };
}

/**
 * This build (dist/) and a baseline build side by side: `rounds` times, each build in turn is
 * opened on a page of its own with `max-generations=1` (so that no later generation is
 * simulated behind the measurement), its generation 1 simulated and its playback held paused
 * (every frame still draws every skeleton's recorded pose and renders the scene with its
 * shadows), measured over `seconds`, and closed. One page at a time: a second page, even frozen
 * (Chrome's lifecycle state), halved the first one's frame rate here, and alternating lets a
 * load on the machine fall on both builds alike.
 */
async function compareBuilds(
  baselineSpec: string,
  o: { population: number; seconds: number; rounds: number; engine: string; json: boolean },
): Promise<void> {
  const base = baselineBuild(baselineSpec);
  const builds = [
    { label: 'this build (dist/)', dir: 'dist' },
    { label: base.label, dir: base.dir },
  ];
  const served: Served[] = [];
  const browser = await launch();
  try {
    for (const b of builds) served.push(await servePreview(b.dir));
    const drawn: { triangles: number; calls: number }[] = [];
    const windows: Awaited<ReturnType<typeof measureFrames>>[][] = builds.map(() => []);
    const still: StillPicture[][] = builds.map(() => []);
    for (let r = 0; r < o.rounds; r++) {
      for (const [k, s] of served.entries()) {
        const context = await browser.newContext({ viewport: { width: 1400, height: 820 } });
        const page = await context.newPage();
        await page.goto(`${s.url}?population=${o.population}&seed=1&engine=${o.engine}&max-generations=1`);
        await waitForPage(page, "document.body.dataset.activity === 'playing'", { timeout: 900_000, interval: 100 });
        await page.click('#pause');
        await waitForPage(page, "document.body.dataset.activity === 'paused'");
        // The paused playback drawn every frame (a build from before 2026-12-25 always did).
        await page.evaluate('window.standup.drawEveryFrame?.(true)');
        const cdp = await context.newCDPSession(page);
        await cdp.send('Performance.enable');
        windows[k]!.push(await measureFrames(page, cdp, o.seconds));
        drawn[k] = (await page.evaluate('window.standup.renderInfo()')) as { triangles: number; calls: number };
        await context.close();
        still[k]!.push(await measureStill(browser, s.url, o.population, o.seconds));
        console.error(`round ${r + 1} of ${o.rounds}, ${builds[k]!.label}: ${windows[k]!.at(-1)!.framesPerSecond.toFixed(2)} frames/s`);
      }
    }
    const median = (xs: number[]) => {
      const v = [...xs].sort((a, b) => a - b);
      const m = Math.floor(v.length / 2);
      return v.length % 2 ? v[m]! : (v[m - 1]! + v[m]!) / 2;
    };
    const figures = builds.map((b, k) => ({
      build: b.label,
      triangles: drawn[k]!.triangles,
      drawCalls: drawn[k]!.calls,
      framesPerSecond: Number(median(windows[k]!.map((w) => w.framesPerSecond)).toFixed(2)),
      scriptMsPerFrame: Number(median(windows[k]!.map((w) => w.scriptMsPerFrame)).toFixed(2)),
      taskMsPerFrame: Number(median(windows[k]!.map((w) => w.taskMsPerFrame)).toFixed(1)),
      windows: windows[k]!.map((w) => Number(w.framesPerSecond.toFixed(2))),
      stillChromiumCores: Number(median(still[k]!.map((w) => w.chromiumCores)).toFixed(2)),
      stillFramesDrawnPerSecond: Number(median(still[k]!.map((w) => w.framesDrawnPerSecond)).toFixed(1)),
    }));
    const [now, then] = figures as [(typeof figures)[0], (typeof figures)[0]];
    const ratio = Number((now.framesPerSecond / then.framesPerSecond).toFixed(2));
    const stillRatio = Number((now.stillChromiumCores / then.stillChromiumCores).toFixed(3));
    if (o.json)
      console.log(
        JSON.stringify({
          population: o.population,
          seconds: o.seconds,
          rounds: o.rounds,
          builds: figures,
          framesPerSecondRatio: ratio,
          stillChromiumCoresRatio: stillRatio,
        }),
      );
    else {
      console.log(
        `${o.population} skeletons, a paused playback, ${o.rounds} windows of ${o.seconds} s for each build, one page at a time, alternating (software WebGL):`,
      );
      for (const f of figures)
        console.log(
          `  ${f.build}: ${f.framesPerSecond} frames/s (windows ${f.windows.join(', ')}), ` +
            `script ${f.scriptMsPerFrame} ms/frame, all main-thread tasks ${f.taskMsPerFrame} ms/frame, ` +
            `${f.triangles} triangles in ${f.drawCalls} draw calls a frame`,
        );
      console.log(`frames per second, this build over the baseline: ${ratio}×`);
      console.log(
        `a still picture (the run ended, ${o.population} skeletons, ${o.seconds} s), Chromium's CPU in cores (all its processes):`,
      );
      for (const f of figures) console.log(`  ${f.build}: ${f.stillChromiumCores} cores, ${f.stillFramesDrawnPerSecond} frames drawn/s`);
      console.log(`Chromium's CPU on a still picture, this build over the baseline: ${stillRatio}×`);
    }
  } finally {
    await browser.close();
    for (const s of served) await s.stop();
    base.cleanUp();
  }
}
