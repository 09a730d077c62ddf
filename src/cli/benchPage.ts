/**
 * `npm run bench:page [-- --population N] [-- --seconds S] [-- --json]`
 * Main-thread cost per frame of the live demo in headless Chromium: serves the built app,
 * lets the skeletons play back in real time and reads Chrome's own counters (script and task
 * time) over the window, with the frames drawn in it.
 */
import { launch, servePreview } from '../../tests/browser/harness';
import type { OptionSpec } from './args';
import { UsageError, describeOptions, parseArgs, runMain } from './args';

const EXTRA: OptionSpec[] = [
  { name: 'population', kind: 'value', description: 'skeletons on the page (default 10)' },
  { name: 'seconds', kind: 'value', description: 'measured window in seconds (default 6)' },
  { name: 'json', kind: 'switch', description: 'print the figures as one JSON object' },
];
const USAGE = `usage: npm run bench:page -- [options]   (run \`npm run build\` first)\n${describeOptions([], EXTRA)}`;

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), [], EXTRA);
  const population = Number(args.values.get('population') ?? 10);
  const seconds = Number(args.values.get('seconds') ?? 6);
  if (!Number.isInteger(population) || population < 2) throw new UsageError('--population: expected an integer of 2 or more');
  if (!(seconds > 0)) throw new UsageError('--seconds: expected a positive number');
  const served = await servePreview();
  const browser = await launch();
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 820 } });
    await page.goto(`${served.url}?population=${population}&seed=1`);
    // Measure while skeletons move: wait for the first generation's playback to start.
    await page.waitForFunction("/showing generation/.test(document.querySelector('#status')?.textContent ?? '')", null, { timeout: 120_000 });
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Performance.enable');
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
    const renderInfo = await page.evaluate('window.standup.renderInfo()');
    const scriptMs = ((after.ScriptDuration! - before.ScriptDuration!) * 1000) / frames;
    const taskMs = ((after.TaskDuration! - before.TaskDuration!) * 1000) / frames;
    const figures = {
      population,
      frames,
      framesPerSecond: Number((frames / seconds).toFixed(1)),
      scriptMsPerFrame: Number(scriptMs.toFixed(2)),
      taskMsPerFrame: Number(taskMs.toFixed(2)),
      renderInfo,
    };
    if (args.switches.has('json')) console.log(JSON.stringify(figures));
    else {
      console.log(`${population} skeletons, ${frames} frames in ${seconds} s: ${figures.framesPerSecond} frames/s (software WebGL)`);
      console.log(`main-thread scripting: ${figures.scriptMsPerFrame} ms/frame; all main-thread tasks: ${figures.taskMsPerFrame} ms/frame`);
      console.log(`draw calls per frame: ${JSON.stringify(renderInfo)}`);
    }
  } finally {
    await browser.close();
    await served.stop();
  }
});
