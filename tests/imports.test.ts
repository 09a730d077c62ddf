/**
 * The source tree's imports: no cycle anywhere in src (type imports count), and the layers above
 * the core reach each of its rooms (body, search, run) only through its index.ts. The checker
 * itself is tested on a planted cycle, so that a silent scanner cannot pass.
 */
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { cycles, importGraph, sourceFiles } from './importGraph';

const ROOT = process.cwd();

describe('the import graph', () => {
  it('has no cycle in src', () => {
    const graph = importGraph(ROOT, sourceFiles(ROOT, 'src'));
    expect(graph.size).toBeGreaterThan(50);
    expect([...graph.values()].flat().length).toBeGreaterThan(150);
    expect(cycles(graph).map((c) => c.join(' -> '))).toEqual([]);
  });

  it('finds a cycle, type-only imports and index files included', () => {
    const dir = mkdtempSync(join(tmpdir(), 'cycle-'));
    try {
      mkdirSync(join(dir, 'src/room'), { recursive: true });
      writeFileSync(join(dir, 'src/a.ts'), "import { b } from './room';\nexport const a = b;\n");
      writeFileSync(join(dir, 'src/room/index.ts'), "export * from './b';\n");
      writeFileSync(join(dir, 'src/room/b.ts'), "import type { A } from '../c';\nexport const b = 1;\nexport type B = A;\n");
      writeFileSync(join(dir, 'src/c.ts'), "export type A = typeof import('./a');\n");
      const found = cycles(importGraph(dir, sourceFiles(dir, 'src')));
      expect(found).toHaveLength(1);
      expect([...found[0]!].sort()).toEqual(['src/a.ts', 'src/c.ts', 'src/room/b.ts', 'src/room/index.ts']);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('outside the core, every import of core/body, core/search, core/task or core/run goes through its index.ts', () => {
    const files = sourceFiles(ROOT, 'src').filter((f) => !f.startsWith('src/core/'));
    const deep = [...importGraph(ROOT, files)].flatMap(([file, targets]) =>
      targets.filter((t) => /^src\/core\/(body|search|task|run)\//.test(t) && !t.endsWith('/index.ts')).map((t) => `${file} -> ${t}`),
    );
    expect(files.length).toBeGreaterThan(30);
    expect(deep).toEqual([]);
  });

  it('inside the core, the rooms depend one way: search on nothing, body on search, task on both, run on all three', () => {
    const graph = importGraph(ROOT, sourceFiles(ROOT, 'src/core'));
    const room = (f: string) => /^src\/core\/(body|search|task|run)\//.exec(f)?.[1];
    const allowed: Record<string, string[]> = {
      search: ['search'],
      body: ['body', 'search'],
      task: ['task', 'body', 'search'],
      run: ['run', 'task', 'body', 'search'],
    };
    expect(new Set([...graph.keys()].map(room))).toEqual(new Set(Object.keys(allowed)));
    const wrong = [...graph].flatMap(([file, targets]) =>
      targets.filter((t) => !allowed[room(file)!]!.includes(room(t)!)).map((t) => `${file} -> ${t}`),
    );
    expect(wrong).toEqual([]);
  });
});
