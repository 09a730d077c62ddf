/**
 * The layer rules are the compiler's, not a convention: in a copy of the repository, the clean
 * tree type-checks, and a file that breaks a rule makes the check of its layer fail with the
 * error that names the rule (see the tsconfig files and the README's "Layout" section).
 */
import { execFile } from 'node:child_process';
import { cpSync, mkdtempSync, readFileSync, readdirSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

const run = promisify(execFile);
const ROOT = process.cwd();
const TSC = join(ROOT, 'node_modules/typescript/bin/tsc');
const NOT_A_MODULE = /TS2306: File '.*package-import-not-allowed-here\.d\.ts' is not a module/;
const NOT_IN_PROJECT = (target: string) =>
  new RegExp(`TS6307: File '.*${target.replace(/[./]/g, '\\$&')}' is not listed within the file list of project`);

interface Violation {
  /** What the file does wrong. */
  readonly rule: string;
  readonly file: string;
  readonly text: string;
  /** The project whose check must fail. */
  readonly project: string;
  readonly error: RegExp;
}

const VIOLATIONS: readonly Violation[] = [
  {
    rule: 'the DOM in the core',
    file: 'src/core/violation-document.ts',
    text: 'export const title = document.title;',
    project: 'core',
    error: /TS2584: Cannot find name 'document'/,
  },
  {
    rule: 'window in the core',
    file: 'src/core/violation-window.ts',
    text: 'export const size = window.innerWidth;',
    project: 'core',
    error: /TS2304: Cannot find name 'window'/,
  },
  {
    rule: 'Node globals in the core',
    file: 'src/core/violation-process.ts',
    text: 'export const env = process.env;',
    project: 'core',
    error: /TS2591: Cannot find name 'process'/,
  },
  {
    rule: 'a Node module in the core',
    file: 'src/core/violation-node.ts',
    text: "import { readFileSync } from 'node:fs';\nexport const read = readFileSync;",
    project: 'core',
    error: NOT_A_MODULE,
  },
  {
    rule: 'three.js in the core',
    file: 'src/core/violation-three.ts',
    text: "import { Vector3 } from 'three';\nexport const v = new Vector3();",
    project: 'core',
    error: NOT_A_MODULE,
  },
  {
    rule: 'Rapier in the core',
    file: 'src/core/violation-rapier.ts',
    text: "import RAPIER from '@dimforge/rapier3d-compat';\nexport const r = RAPIER;",
    project: 'core',
    error: NOT_A_MODULE,
  },
  {
    rule: 'physics code in the core',
    file: 'src/core/violation-layer.ts',
    text: "import { loadRapier } from '../physics/rapier';\nexport const load = loadRapier;",
    project: 'core',
    error: NOT_IN_PROJECT('src/physics/rapier.ts'),
  },
  {
    rule: 'app code in physics',
    file: 'src/physics/violation-app.ts',
    text: "import { parsePageSettings } from '../app/pageSettings';\nexport const parse = parsePageSettings;",
    project: 'physics',
    error: NOT_IN_PROJECT('src/app/pageSettings.ts'),
  },
  {
    rule: 'worker code in physics',
    file: 'src/physics/violation-worker.ts',
    text: "import type { ToWorker } from '../worker/protocol';\nexport type T = ToWorker;",
    project: 'physics',
    error: NOT_IN_PROJECT('src/worker/protocol.ts'),
  },
  {
    rule: 'three.js in physics',
    file: 'src/physics/violation-three.ts',
    text: "import { Vector3 } from 'three';\nexport const v = new Vector3();",
    project: 'physics',
    error: NOT_A_MODULE,
  },
  {
    rule: 'test code in src',
    file: 'src/cli/violation-tests.ts',
    text: "import { MALFORMED_RUN_FILES } from '../../tests/malformedRunFiles';\nexport const files = MALFORMED_RUN_FILES;",
    project: 'cli',
    error: NOT_IN_PROJECT('tests/malformedRunFiles.ts'),
  },
  {
    rule: 'the job queue in the worker layer (it is the command line’s)',
    file: 'src/worker/violation-bullmq.ts',
    text: "import { Queue } from 'bullmq';\nexport const q = Queue;",
    project: 'worker',
    error: NOT_A_MODULE,
  },
  {
    rule: 'Redis in physics',
    file: 'src/physics/violation-ioredis.ts',
    text: "import { Redis } from 'ioredis';\nexport const r = Redis;",
    project: 'physics',
    error: NOT_A_MODULE,
  },
  {
    rule: 'Redis on the page',
    file: 'src/app/violation-ioredis.ts',
    text: "import { Redis } from 'ioredis';\nexport const r = Redis;",
    project: 'app',
    error: NOT_A_MODULE,
  },
  {
    rule: 'Rapier on the page',
    file: 'src/app/violation-rapier.ts',
    text: "import RAPIER from '@dimforge/rapier3d-compat';\nexport const r = RAPIER;",
    project: 'app',
    error: NOT_A_MODULE,
  },
];

let copy: string;

/** Runs tsc in the copy; resolves with its exit code and output (errors are on stdout). */
async function tsc(args: readonly string[]): Promise<{ code: number; output: string }> {
  try {
    const { stdout, stderr } = await run(process.execPath, [TSC, ...args], { cwd: copy });
    return { code: 0, output: stdout + stderr };
  } catch (e) {
    const failed = e as { code?: number; stdout?: string; stderr?: string };
    return { code: failed.code ?? -1, output: `${failed.stdout ?? ''}${failed.stderr ?? ''}` };
  }
}

beforeAll(() => {
  copy = mkdtempSync(join(tmpdir(), 'boundaries-'));
  cpSync(join(ROOT, 'src'), join(copy, 'src'), { recursive: true });
  cpSync(join(ROOT, 'tests'), join(copy, 'tests'), { recursive: true });
  cpSync(join(ROOT, 'vite.config.ts'), join(copy, 'vite.config.ts'));
  // The copy's build output stays in the copy (the real node_modules is shared through a link).
  for (const name of readdirSync(ROOT).filter((n) => /^tsconfig.*\.json$/.test(n))) {
    writeFileSync(join(copy, name), readFileSync(join(ROOT, name), 'utf8').replaceAll('node_modules/.tsbuild/', 'build/'));
  }
  symlinkSync(join(ROOT, 'node_modules'), join(copy, 'node_modules'), 'dir');
});

afterAll(() => {
  if (copy) rmSync(copy, { recursive: true, force: true });
});

describe('the layer boundaries', () => {
  it('the clean tree passes the type check, and every rule-breaking file fails the check of its layer', async () => {
    const clean = await tsc(['-b']);
    expect(clean.output).toBe('');
    expect(clean.code).toBe(0);

    for (const v of VIOLATIONS) writeFileSync(join(copy, v.file), `${v.text}\n`);
    // Each layer on its own (`-p`), against the declarations the clean build left for the
    // layers it references, so that a failing layer does not hide the others.
    const projects = [...new Set(VIOLATIONS.map((v) => v.project))];
    const results = new Map(await Promise.all(projects.map(async (p) => [p, await tsc(['-p', `tsconfig.${p}.json`])] as const)));
    for (const v of VIOLATIONS) {
      const result = results.get(v.project)!;
      expect(result.code, `${v.rule}: tsconfig.${v.project}.json must fail`).not.toBe(0);
      const lines = result.output.split('\n').filter((l) => l.startsWith(`${v.file}(`));
      expect(lines.join('\n'), `${v.rule} (${v.file})`).toMatch(v.error);
    }
  });

  it('no file in src/core pulls a library or types in with a triple-slash directive', () => {
    const files = readdirSync(join(ROOT, 'src/core'), { recursive: true, encoding: 'utf8' }).filter((name) => name.endsWith('.ts'));
    // The rooms' files are found too (body, search, run), not only the core's top level.
    expect(files.filter((name) => name.includes('/')).length).toBeGreaterThan(20);
    for (const name of files) {
      expect(readFileSync(join(ROOT, 'src/core', name), 'utf8'), name).not.toMatch(/^\/\/\/\s*<reference/m);
    }
  });
});
