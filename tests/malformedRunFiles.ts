/**
 * Malformed run files, each made from a good one (a saved run of 3 skeletons and at least 2
 * generations), with the message that must name what is wrong. Node's parser test and the
 * page's load test both try every one.
 */
export interface MalformedRunFile {
  readonly name: string;
  readonly make: (good: string) => string;
  readonly message: RegExp;
}

/** A run file's text with `f` applied to its parsed object. */
export const editRunFile = (f: (o: Record<string, any>) => void) => (good: string) => {
  const o = JSON.parse(good);
  f(o);
  return JSON.stringify(o);
};

export const MALFORMED_RUN_FILES: readonly MalformedRunFile[] = [
  { name: 'not JSON', make: () => 'hello', message: /not valid JSON/ },
  { name: 'empty', make: () => '', message: /not valid JSON/ },
  { name: 'truncated', make: (good) => good.slice(0, good.length / 2), message: /not valid JSON.*truncated/ },
  { name: 'an array', make: () => '[1,2,3]', message: /file: expected an object/ },
  {
    name: 'a foreign JSON file',
    make: () => JSON.stringify({ name: 'standup-evolution', version: '0.1.0' }),
    message: /formatVersion: missing: this is not a stand-up run file/,
  },
  { name: 'a future version', make: editRunFile((o) => (o.formatVersion = 10)), message: /formatVersion: version 10 is newer/ },
  {
    name: 'a task named otherwise in its settings',
    make: editRunFile((o) => (o.settings.task = 'trampoline')),
    message: /task\.name: "floor-sit" differs from settings\.task "trampoline"/,
  },
  { name: 'no task data', make: editRunFile((o) => delete o.task), message: /task: missing/ },
  {
    name: 'a task field out of range',
    make: editRunFile((o) => (o.task.boxes.hipsHalf = [0.25, -1, 0.4])),
    message: /task\.boxes\.hipsHalf\[1\]: expected a number from 0\.001 to 3, got -1/,
  },
  {
    name: 'a shipped task that is not as this version ships it',
    make: editRunFile((o) => (o.task.label = 'From the floor, otherwise')),
    message: /task: differs from the shipped task floor-sit of this version/,
  },
  {
    name: 'burst sites that are not its task’s',
    make: editRunFile((o) => o.burst.sites.pop()),
    message: /burst\.sites: .* are not the sites of task floor-sit/,
  },
  {
    name: 'motion-gene intervals its task does not have',
    make: editRunFile((o) => (o.burst.motionIntervals = { 'rise.seconds': [1, 2] })),
    message: /burst\.motionIntervals: are not the motion-gene intervals of task floor-sit/,
  },
  {
    name: 'a file of format 1 (impulse-only genomes)',
    make: editRunFile((o) => (o.formatVersion = 1)),
    message: /formatVersion: version 1 holds impulse-only genomes .* start a new run/,
  },
  {
    name: 'a file of format 2 (one stance for both legs)',
    make: editRunFile((o) => (o.formatVersion = 2)),
    message: /formatVersion: version 2 holds genomes whose stance has one hip flexion .* start a new run/,
  },
  {
    name: 'a file of format 3 (stances over the toes)',
    make: editRunFile((o) => (o.formatVersion = 3)),
    message: /formatVersion: version 3 holds stances that could stand with the weight over the toes.* start a new run/,
  },
  ...[4, 5].map((version) => ({
    name: `a file of format ${version} (without the rise's lean and order of the legs, the stance's chest and neck)`,
    make: editRunFile((o) => (o.formatVersion = version)),
    message: new RegExp(`formatVersion: version ${version} holds genomes without the four genes this version adds .* start a new run`),
  })),
  {
    name: "a file of format 6 (the stance's chest, neck and width on narrower intervals)",
    make: editRunFile((o) => (o.formatVersion = 6)),
    message: /formatVersion: version 6 drew the stance's chest, neck and width from narrower intervals.* start a new run/,
  },
  {
    name: 'a file of format 7 (stances over the heels, clones of tied bests in another turn)',
    make: editRunFile((o) => (o.formatVersion = 7)),
    message: /formatVersion: version 7 holds stances that could stand with the weight over the heels.* start a new run/,
  },
  {
    name: 'an engine build this program does not have',
    make: editRunFile((o) => (o.engine = '@dimforge/rapier3d-compat@0.9.0')),
    message: /engine: unknown engine build "@dimforge\/rapier3d-compat@0\.9\.0"; this program has /,
  },
  { name: 'a negative σ', make: editRunFile((o) => (o.settings.sigma = -1)), message: /settings\.sigma: sigma: must be between 0 and 1/ },
  { name: 'a text σ', make: editRunFile((o) => (o.settings.sigma = 'lots')), message: /settings\.sigma/ },
  {
    name: 'a population that disagrees with its fitness arrays',
    make: editRunFile((o) => (o.history[0].fitness = [1, 2])),
    message: /history\[0\]\.fitness: expected 3 entries/,
  },
  {
    name: 'a gap in the generations',
    make: editRunFile((o) => (o.history[1].generation = 5)),
    message: /history\[1\]\.generation: expected an integer from 2 to 2/,
  },
  {
    name: 'a genome of the wrong length',
    make: editRunFile((o) => o.genomes[0][1].pop()),
    message: /genomes\[0\]\[1\]: expected \d+ entries/,
  },
  {
    name: 'a text where a gene belongs',
    make: editRunFile((o) => (o.checkpoint.strategy.population[0][3] = 'x')),
    message: /checkpoint\.strategy\.population\[0\]\[3\]: expected a finite number/,
  },
  { name: 'a missing checkpoint', make: editRunFile((o) => delete o.checkpoint), message: /checkpoint: expected an object/ },
  {
    name: 'a body without rotation',
    make: editRunFile((o) => delete o.checkpoint.outcomes[2].bodies[4].rotation),
    message: /checkpoint\.outcomes\[2\]\.bodies\[4\]\.rotation: expected an array/,
  },
  {
    name: 'an unknown status',
    make: editRunFile((o) => (o.checkpoint.outcomes[0].status = 'asleep')),
    message: /checkpoint\.outcomes\[0\]\.status: unknown status/,
  },
  { name: 'a seed that differs from its settings', make: editRunFile((o) => (o.seed = 10)), message: /seed: differs from settings\.seed/ },
  // Gene 5 is an impulse of Spine1's burst, in [7, 11.5] N s; gene 0 its start time, in [0, 0.3] s.
  {
    name: 'an impulse above its interval',
    make: editRunFile((o) => (o.genomes[0][2][5] = 12.5)),
    message: /genomes\[0\]\[2\]\[5\]: 12\.5 is outside its interval \[7, 11\.5\]/,
  },
  {
    name: 'a start time before 0',
    make: editRunFile((o) => (o.genomes[1][0][0] = -0.1)),
    message: /genomes\[1\]\[0\]\[0\]: -0\.1 is outside its interval \[0, 0\.3\]/,
  },
  {
    name: 'a standing count that disagrees with the fitness',
    make: editRunFile((o) => {
      const row = o.history[1];
      row.fitness = [0, 0.2, 0];
      row.standing = 1;
      row.best = 1;
      row.worst = 2;
    }),
    message: /history\[1\]\.standing: 1 differs from the fitness, in which 2 stand/,
  },
  {
    name: 'a best that is not the best',
    make: editRunFile((o) => Object.assign(o.history[0], { fitness: [0.4, 0.1, 0.7], standing: 0, best: 1, worst: 3 })),
    message: /history\[0\]\.best: skeleton 1 is not the best \(skeleton 2 has Ψ 0\.1 < 0\.4\)/,
  },
  {
    name: 'a best tied with a lower index',
    make: editRunFile((o) => Object.assign(o.history[0], { fitness: [0.2, 0, 0], standing: 2, best: 3, worst: 1 })),
    message: /history\[0\]\.best: skeleton 3 is not the best \(skeleton 2 has the same Ψ 0 and the lower index, which ranks first\)/,
  },
  {
    name: 'a worst that is not the worst',
    make: editRunFile((o) => Object.assign(o.history[1], { fitness: [0.4, 0.1, 0.7], standing: 0, best: 2, worst: 1 })),
    message: /history\[1\]\.worst: skeleton 1 is not the worst \(skeleton 3 has Ψ 0\.7 > 0\.4\)/,
  },
  {
    name: 'a worst tied with a higher index',
    make: editRunFile((o) => Object.assign(o.history[1], { fitness: [0.5, 0, 0.5], standing: 1, best: 2, worst: 1 })),
    message: /history\[1\]\.worst: skeleton 1 is not the worst \(skeleton 3 has the same Ψ 0\.5 and the higher index, which ranks last\)/,
  },
];
