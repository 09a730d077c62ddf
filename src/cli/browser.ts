/**
 * The built app in a real browser, for the browser tests and `npm run bench:page`: builds
 * nothing itself (run `npm run build` first, as the test script does), serves dist/ with
 * `vite preview` on a free localhost port and drives Debian's Chromium through playwright-core.
 */
import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync } from 'node:fs';
import { createServer } from 'node:net';
import { resolve } from 'node:path';
import type { Browser, Page } from 'playwright-core';
import { chromium } from 'playwright-core';

export const CHROMIUM = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';

/**
 * Flags with which Debian's Chromium runs headless here and still renders WebGL2 (in software,
 * through SwiftShader: there is no GPU), with a fresh profile and no background traffic.
 */
export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-quic',
  '--no-first-run',
];

export function chromiumAvailable(): boolean {
  return existsSync(CHROMIUM);
}

async function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const srv = createServer();
    srv.listen(0, '127.0.0.1', () => {
      const address = srv.address();
      srv.close(() => (typeof address === 'object' && address ? resolve(address.port) : reject(new Error('no port'))));
    });
  });
}

export interface Served {
  readonly url: string;
  readonly stop: () => Promise<void>;
}

/**
 * Serves a built app with vite preview: dist/, or `outDir` (another build, for a benchmark that
 * sets two side by side).
 */
export async function servePreview(outDir = 'dist'): Promise<Served> {
  if (!existsSync(`${outDir}/index.html`))
    throw new Error(
      outDir === 'dist'
        ? 'dist/ is missing: run `npm run build` before the browser tests'
        : `${outDir}: no built app there (no index.html)`,
    );
  const port = await freePort();
  // The vite binary itself (not npx) in its own process group, so that stop() ends it; the lock
  // bypass lets several previews of this project (parallel test files, a benchmark) coexist.
  const child: ChildProcess = spawn(
    process.execPath,
    [
      'node_modules/vite/bin/vite.js',
      'preview',
      '--outDir',
      resolve(outDir),
      '--port',
      String(port),
      '--strictPort',
      '--host',
      '127.0.0.1',
      '--bypass-lock',
    ],
    { stdio: ['ignore', 'ignore', 'pipe'], detached: true },
  );
  // What vite says on its way out, for the message when it does not start.
  let said = '';
  let exited: number | null = null;
  child.stderr?.on('data', (chunk: Buffer) => {
    said = (said + chunk.toString()).slice(-2000);
  });
  child.on('exit', (code) => {
    exited = code ?? -1;
  });
  const url = `http://127.0.0.1:${port}/`;
  const deadline = Date.now() + 30_000;
  for (;;) {
    try {
      const res = await fetch(url);
      if (res.ok) break;
    } catch {
      // not up yet
    }
    if (exited !== null || Date.now() > deadline) {
      if (exited === null && child.pid) process.kill(-child.pid, 'SIGTERM');
      throw new Error(
        `vite preview of ${outDir} did not start${exited !== null ? ` (exit ${exited})` : ' within 30 s'}${said.trim() ? `: ${said.trim()}` : ''}`,
      );
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  child.stderr?.resume();
  return {
    url,
    stop: async () => {
      if (child.pid) process.kill(-child.pid, 'SIGTERM');
      await new Promise((r) => setTimeout(r, 100));
    },
  };
}

export async function launch(): Promise<Browser> {
  return chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS, headless: true });
}

/** Records every Content-Security-Policy violation the page reports, in `window.cspViolations`. */
const CSP_LISTENER = `window.cspViolations = [];
document.addEventListener('securitypolicyviolation', (e) => window.cspViolations.push(e.violatedDirective + ' ' + e.blockedURI));`;

export interface OpenedPage {
  readonly page: Page;
  /** Console errors and uncaught page errors, as they come. */
  readonly errors: string[];
  /** The Content-Security-Policy violations the page reported so far. */
  readonly cspViolations: () => Promise<string[]>;
  /** The URL of every request the page and its workers made, in order, from the first. */
  readonly requests: string[];
}

export interface OpenOptions {
  readonly viewport?: { width: number; height: number };
  readonly deviceScaleFactor?: number;
  /** Script run in the page before its own (an observer a test needs from the start). */
  readonly initScript?: string;
}

/** Opens a page (1400x820 unless `viewport` says otherwise) and collects errors and CSP violations. */
export async function openPage(browser: Browser, url: string, options: OpenOptions = {}): Promise<OpenedPage> {
  const context = await browser.newContext({
    viewport: options.viewport ?? { width: 1400, height: 820 },
    deviceScaleFactor: options.deviceScaleFactor ?? 1,
  });
  const page = await context.newPage();
  const errors: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(String(e)));
  const requests: string[] = [];
  context.on('request', (r) => requests.push(r.url()));
  await page.addInitScript(CSP_LISTENER);
  if (options.initScript) await page.addInitScript(options.initScript);
  await page.goto(url);
  return { page, errors, requests, cspViolations: async () => (await page.evaluate('window.cspViolations')) as string[] };
}

export interface WaitOptions {
  /** Milliseconds before giving up (default 120 s). */
  readonly timeout?: number;
  /** Milliseconds between checks (default 250). */
  readonly interval?: number;
  /** Called after every check with the page's state, so that a slow wait shows life. */
  readonly onCheck?: (state: Readonly<Record<string, string | undefined>>) => void;
}

/**
 * Waits until `condition` (an expression, evaluated in the page) is true, polling from Node.
 * Not `page.waitForFunction`, which evaluates its predicate with `eval` inside the page: the
 * built page's Content-Security-Policy (no 'unsafe-eval') refuses that. On a timeout the error
 * names the condition and the page's last `document.body.dataset`.
 */
export async function waitForPage(page: Page, condition: string, options: WaitOptions = {}): Promise<void> {
  const deadline = Date.now() + (options.timeout ?? 120_000);
  for (;;) {
    const [met, state] = (await page.evaluate(`[Boolean(${condition}), { ...document.body.dataset }]`)) as [
      boolean,
      Record<string, string | undefined>,
    ];
    options.onCheck?.(state);
    if (met) return;
    if (Date.now() > deadline) throw new Error(`timed out waiting for ${condition}; the page's state: ${JSON.stringify(state)}`);
    await new Promise((r) => setTimeout(r, options.interval ?? 250));
  }
}
