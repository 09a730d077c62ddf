import { availableParallelism } from 'node:os';
import type { Plugin } from 'vite';
import { defineConfig } from 'vitest/config';

/**
 * The built page's Content-Security-Policy. Everything comes from the page's own origin; the
 * physics engine compiles its WebAssembly from bytes, which needs 'wasm-unsafe-eval' (and
 * nothing else: no 'unsafe-eval', no inline script or style sheet; uPlot sets styles through
 * the CSSOM, which style-src allows). Blob URLs are the downloads the page makes.
 */
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self'",
  "style-src 'self'",
  "img-src 'self' data: blob:",
  "connect-src 'self'",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'self'",
].join('; ');

/**
 * Puts the policy into the built index.html as a meta element (any static host then serves the
 * page with it). Build only: the dev server injects inline scripts and style elements for hot
 * reloading, which the policy would block.
 */
function contentSecurityPolicy(): Plugin {
  return {
    name: 'standup-content-security-policy',
    apply: 'build',
    transformIndexHtml: {
      order: 'post',
      handler: () => [
        { tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CONTENT_SECURITY_POLICY }, injectTo: 'head-prepend' },
      ],
    },
  };
}

/** The test files that run the physics engine, worker threads, the command line or the compiler: minutes, not seconds. */
const SLOW_TESTS = [
  'tests/physics.test.ts',
  'tests/credibility.test.ts',
  'tests/pool.test.ts',
  'tests/cli.test.ts',
  'tests/boundaries.test.ts',
  'tests/bvh.test.ts',
  'tests/glb.test.ts',
  'tests/runFile.test.ts',
  'tests/motionEvolution.test.ts',
  'tests/tasks.test.ts',
];
/**
 * The test files that need Redis: each starts its own redis-server (Debian's, /usr/bin/redis-server)
 * on a free loopback port, and real `npm run worker` processes.
 */
const QUEUE_TESTS = ['tests/queue*.test.ts'];
/**
 * The worker's chunks are named after what they hold, so that each engine build is a file named
 * after its package (the page fetches only the one it runs; tests/browser checks which).
 */
function workerChunkName(chunk: { readonly name: string; readonly moduleIds: readonly string[] }): string {
  for (const pkg of ['rapier3d-simd-compat', 'rapier3d-compat']) {
    if (chunk.moduleIds.some((id) => id.includes(`/@dimforge/${pkg}/`))) return `assets/${pkg}-[hash].js`;
  }
  return 'assets/[name]-[hash].js';
}

export default defineConfig({
  root: 'src',
  publicDir: '../public',
  plugins: [contentSecurityPolicy()],
  build: { outDir: '../dist', emptyOutDir: true, target: 'es2022' },
  worker: { format: 'es', rolldownOptions: { output: { chunkFileNames: workerChunkName } } },
  server: { host: '127.0.0.1', port: 5173 },
  // vite preview (the browser tests, bench:page) also sends the policy as a header, which
  // covers the physics worker too: a worker script takes its policy from its own response.
  preview: { host: '127.0.0.1', port: 4173, headers: { 'Content-Security-Policy': CONTENT_SECURITY_POLICY } },
  test: {
    root: '.',
    // Vitest's default is one worker fewer than the cores, which on a 2-core machine runs every
    // file in turn (705 s measured); two let the physics files run beside the browser files (719 s
    // in all on 2026-12-25). Three were slower (776 s the same day; set here, as the projects
    // take it from this config and not from the command line's --maxWorkers): the tests are bound
    // by the two cores, not by their waits.
    maxWorkers: Math.max(2, availableParallelism() - 1),
    testTimeout: 120_000,
    hookTimeout: 120_000,
    // Three tiers, one `npm test` for all: `npm run test:unit` (pure code, well under a minute),
    // `npm run test:physics` (the real engine, worker threads, the command line and the compiler)
    // and `npm run test:browser` (Chromium against the built page). A new test file is a unit
    // test unless it is listed with the slow ones. `npm run test:queue`, the queue tier, runs the
    // evaluations through BullMQ on redis-servers of its own.
    projects: [
      { extends: true, test: { name: 'unit', include: ['tests/*.test.ts'], exclude: [...SLOW_TESTS, ...QUEUE_TESTS] } },
      { extends: true, test: { name: 'physics', include: SLOW_TESTS } },
      { extends: true, test: { name: 'queue', include: QUEUE_TESTS } },
      { extends: true, test: { name: 'browser', include: ['tests/browser/**/*.test.ts'] } },
    ],
  },
});
