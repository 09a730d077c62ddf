/**
 * The page's pure parts, in Node: the playback clock (with an injected time source), the status
 * sentences, reading and comparing settings, and export file names.
 */
import { describe, expect, it } from 'vitest';
import { MAX_PLAYED_GAP_SECONDS, STILLNESS_CHECK_SPEED, Timeline, WallClock } from '../src/app/playbackClock';
import { STILLNESS_SECONDS, stillPartOf } from '../src/app/replay';
import type { PackedFrames } from '../src/core/body';
import type { Activity } from '../src/app/pageState';
import { GenerationRecordings } from '../src/app/recordings';
import { stanceShift } from '../src/app/genePanel';
import { describeActivity, describeProgress, describeStanding, stateOf } from '../src/app/pageState';
import {
  changedRunSettings,
  parsePageSettings,
  readPanelRunSettings,
  settingsToQuery,
  DEFAULT_PAGE_SETTINGS,
  RUN_SETTING_NAMES,
} from '../src/app/pageSettings';
import { DEFAULT_SETTINGS, PAGE_SETTING_SPECS, parseSetting, settingValueHelp, specByName, summarizeFitness } from '../src/core/run';
import { STRATEGY_NAMES } from '../src/core/search';
import { exportFileName } from '../src/app/exports';

/**
 * A wall clock on a time source the test sets (ms), already ticked once at 0, and a timeline of
 * `duration` simulated seconds; `playAt(ms, speed)` moves the time there and plays the gap.
 */
function playbackAt(duration: number) {
  let now = 0;
  const clock = new WallClock(() => now);
  const timeline = new Timeline(duration);
  clock.tick();
  return {
    clock,
    timeline,
    now: () => now,
    playAt: (ms: number, speed = 1) => {
      now = ms;
      return timeline.advance(clock.tick(), speed);
    },
  };
}

describe('the playback clock', () => {
  it('plays a generation in its simulated time at 1x whatever the frame rate', () => {
    for (const framesPerSecond of [4, 60]) {
      const playback = playbackAt(10);
      let frames = 0;
      while (!playback.playAt((++frames * 1000) / framesPerSecond));
      // 10 simulated seconds at 1x end after 10 s of wall time, give or take one frame.
      expect(playback.now() / 1000).toBeGreaterThanOrEqual(10);
      expect(playback.now() / 1000).toBeLessThanOrEqual(10 + 1 / framesPerSecond + 1e-9);
    }
  });

  it('runs at the playback speed', () => {
    const { timeline, playAt } = playbackAt(16);
    playAt(250, 16);
    expect(timeline.time).toBe(4);
    expect(timeline.progress).toBe(0.25);
  });

  it('does not play the time a hidden tab was away, nor a long freeze', () => {
    const { clock, timeline, playAt } = playbackAt(20);
    playAt(500);
    clock.suspend();
    playAt(60_000);
    expect(timeline.time).toBeCloseTo(0.5, 9);
    playAt(60_250);
    expect(timeline.time).toBeCloseTo(0.75, 9);
    // No visibility event (a frozen page): a gap beyond the limit is not played either.
    playAt(60_250 + (MAX_PLAYED_GAP_SECONDS + 1) * 1000);
    expect(timeline.time).toBeCloseTo(0.75, 9);
  });

  it('plays the still part fast when asked, stopping once at its start', () => {
    const still = { from: 4, until: 9 };
    const timeline = new Timeline(9, still);
    // A slow frame of 10 s reaches the still part: it stops at its start (its first pose is drawn).
    expect(timeline.advance(10, 1, true)).toBe(false);
    expect(timeline.time).toBe(4);
    expect(timeline.inStillPart).toBe(true);
    timeline.advance(0.25, 1, true);
    expect(timeline.time).toBeCloseTo(4 + 0.25 * STILLNESS_CHECK_SPEED, 9);
    // 5 s of stillness in 5 / 8 s of wall time.
    expect(timeline.advance(5 / STILLNESS_CHECK_SPEED, 1, true)).toBe(true);
    // Without the option, or at 8x and faster, the still part plays at the playback speed.
    const plain = new Timeline(9, still);
    plain.advance(6, 1, false);
    expect(plain.time).toBe(6);
    const fast = new Timeline(9, still);
    fast.advance(0.75, 16, true);
    expect(fast.time).toBe(9);
  });

  it('finds the still part of a generation: from the last skeleton’s rest to the longest recording’s end', () => {
    const frames = (count: number) => ({ frameCount: count }) as PackedFrames;
    const motions = new Map([
      [0, frames(300)],
      [1, frames(270)],
    ]);
    // 30 frames per second: 10 s and 9 s, both ending at rest: still from 5 s to 10 s.
    expect(stillPartOf(motions, () => true, 1 / 30)).toEqual({ from: 10 - STILLNESS_SECONDS, until: 10 });
    // One ended at the time cap still moving: nothing is still before its end.
    expect(stillPartOf(motions, (i) => i === 1, 1 / 30)).toBeNull();
  });

  it('stops at the end of the timeline', () => {
    const timeline = new Timeline(1);
    expect(timeline.advance(5, 1)).toBe(true);
    expect(timeline.time).toBe(1);
  });
});

describe('the page status', () => {
  it('says what the page does, and keeps the coarse states scripts wait on', () => {
    expect(describeActivity({ kind: 'loading' })).toMatch(/Starting the physics engine/);
    expect(describeActivity({ kind: 'simulating', generation: 3, done: 2, total: 8, unchanged: 2 })).toBe(
      'Simulating generation 3: 2 of 8 skeletons done (2 unchanged, not simulated again)…',
    );
    expect(stateOf({ kind: 'loading' }, false)).toBe('intro');
    expect(stateOf({ kind: 'playing', generation: 1, speed: '1' }, false)).toBe('running');
    expect(stateOf({ kind: 'playing', generation: 1, speed: '1' }, true)).toBe('paused');
    expect(stateOf({ kind: 'limit' }, true)).toBe('paused');
  });
});

describe('the page settings', () => {
  const current = { ...DEFAULT_SETTINGS, seed: 3 };
  const panel = (values: Record<string, string>) => (name: string) => values[name] ?? null;

  it('refuses a panel change with a bad value, naming every bad field', () => {
    const reading = readPanelRunSettings(panel({ population: 'abc', sigma: '-1', seed: '5' }), current);
    expect(reading.run).toBeUndefined();
    expect(reading.problems?.map((p) => p.name)).toEqual(['population', 'sigma']);
    // The panel names a field as the page does.
    expect(reading.problems?.[0]?.message).toBe('Skeletons: expected an integer, got "abc"');
    expect(reading.problems?.[1]?.message).toBe('σ (fraction of range): must be between 0 and 1, got -1');
  });

  it("has one limit per setting, the page's own: Skeletons between 2 and 100 for 0 and for 500 alike", () => {
    for (const population of ['0', '500']) {
      const reading = readPanelRunSettings(panel({ population }), current);
      expect(reading.problems?.[0]?.message).toBe(`Skeletons: must be between 2 and 100, got ${population}`);
      const url = parsePageSettings((name) => (name === 'population' ? population : null));
      expect(url.errors).toEqual([`population: must be between 2 and 100, got ${population}; using the default 10`]);
    }
    // The command line's range is the full one.
    expect(parseSetting(specByName('population')!, '500')).toBe(500);
    expect(() => parseSetting(specByName('population')!, '1001')).toThrow('population: must be between 2 and 1000, got 1001');
  });

  it('builds the command line help and the panel from the same specs', () => {
    expect(PAGE_SETTING_SPECS.map((s) => s.name)).toEqual([...RUN_SETTING_NAMES]);
    expect(settingValueHelp(specByName('population')!)).toBe('integer 2..1000');
    expect(settingValueHelp(specByName('strategy')!)).toBe(STRATEGY_NAMES.join('|'));
    expect(PAGE_SETTING_SPECS.every((s) => s.label)).toBe(true);
    expect(specByName('zero-forces')!.label).toBeNull();
  });

  it('refuses a replace count the population does not allow', () => {
    const reading = readPanelRunSettings(panel({ population: '4', replace: '4' }), current);
    expect(reading.problems?.map((p) => p.name)).toEqual(['replace']);
  });

  it('reads a valid change over the current run and says which settings changed', () => {
    const reading = readPanelRunSettings(panel({ seed: '9', population: '12', sigma: '0.3' }), current);
    expect(reading.run).toMatchObject({ seed: 9, populationSize: 12, sigma: 0.3 });
    expect(changedRunSettings(current, reading.run!)).toEqual(['seed', 'population']);
    expect(changedRunSettings(current, { ...current })).toEqual([]);
  });

  it('falls back to the default for a bad URL value and keeps the good ones', () => {
    const url = new URLSearchParams('population=abc&sigma=-1&seed=4&speed=skip');
    const parsed = parsePageSettings((name) => url.get(name));
    expect(parsed.settings.run).toMatchObject({ seed: 4, populationSize: 10, sigma: DEFAULT_SETTINGS.sigma });
    expect(parsed.settings.speed).toBe('skip');
    expect(parsed.errors).toEqual([
      'population: expected an integer, got "abc"; using the default 10',
      'sigma: must be between 0 and 1, got -1; using the default 0.3',
    ]);
  });

  it('reads the slow-motion speeds from the URL', () => {
    for (const speed of ['0.25', '0.5']) {
      const parsed = parsePageSettings((name) => (name === 'speed' ? speed : null));
      expect(parsed.settings.speed).toBe(speed);
      expect(parsed.errors).toEqual([]);
    }
    expect(describeActivity({ kind: 'playing', generation: 3, speed: '0.25' })).toBe('Playing generation 3 back at 0.25×');
    expect(describeActivity({ kind: 'replaying', what: 'generation 2' })).toBe(
      'Replaying generation 2 (the run is paused: Resume goes on)',
    );
    expect(describeActivity({ kind: 'replaying', what: 'generation 2' }, false)).toBe('Replaying generation 2');
  });

  it('counts the standing in what the scene shows: a replay its end, a held playback its drawn pose, else the last result', () => {
    const replay: Activity = { kind: 'replaying', what: 'generation 2', end: '3 of 10 standing at its end' };
    expect(describeStanding(replay, 10, 7, 10)).toBe('3 of 10 standing at its end');
    expect(describeStanding({ kind: 'paused', at: { playback: 4 } }, 2, 9, 10)).toBe('9/10 standing as drawn');
    expect(describeStanding({ kind: 'paused', at: { result: 4 } }, 2, 2, 10)).toBe('2/10 standing');
    expect(describeStanding({ kind: 'playing', generation: 4, speed: '1' }, 2, 5, 10)).toBe('2/10 standing');
    expect(describeProgress(5, 50, '10/10 standing', 1)).toBe('5 of at most 50 generations done · 10/10 standing · seed 1');
  });

  it('writes only what differs from the defaults into the URL', () => {
    expect(settingsToQuery({ ...DEFAULT_PAGE_SETTINGS, run: { ...DEFAULT_SETTINGS, seed: 7 }, speed: '4' })).toBe('?seed=7&speed=4');
    expect(settingsToQuery({ ...DEFAULT_PAGE_SETTINGS, antialias: 'on' })).toBe('?antialias=on');
  });

  it('reads antialias from the URL: auto by default, on or off, anything else named and refused', () => {
    expect(parsePageSettings(() => null).settings.antialias).toBe('auto');
    for (const choice of ['auto', 'on', 'off'] as const) {
      const parsed = parsePageSettings((name) => (name === 'antialias' ? choice : null));
      expect(parsed.settings.antialias).toBe(choice);
      expect(parsed.errors).toEqual([]);
    }
    const bad = parsePageSettings((name) => (name === 'antialias' ? 'yes' : null));
    expect(bad.settings.antialias).toBe('auto');
    expect(bad.errors).toEqual(['antialias: expected one of auto, on, off, got "yes"; using the default auto']);
  });
});

describe('the recordings kept for replays', () => {
  const motion = (bytes: number) => ({ frames: new Float32Array(bytes / 4), frameCount: 1 });
  it('keeps the latest generations within the budget, counting a recording shared between generations once', () => {
    const recordings = new GenerationRecordings(1000);
    const shared = motion(400);
    recordings.add(1, {
      motions: new Map([
        [0, shared],
        [1, motion(200)],
      ]),
      rested: [true, true],
    });
    // Generation 2 keeps skeleton 1's recording (unchanged, not simulated again).
    recordings.add(2, {
      motions: new Map([
        [0, shared],
        [1, motion(200)],
      ]),
      rested: [true, false],
    });
    expect(recordings.bytes).toBe(800);
    expect(recordings.generations).toEqual([1, 2]);
    // 800 + 400 is over the budget: generation 1 goes; the shared recording stays with generation 2.
    recordings.add(3, { motions: new Map([[0, motion(400)]]), rested: [true] });
    expect(recordings.generations).toEqual([2, 3]);
    expect(recordings.bytes).toBe(1000);
    expect(recordings.get(1)).toBeUndefined();
    expect(recordings.get(2)!.motions.get(0)).toBe(shared);
    // A generation larger than the budget alone is kept alone.
    recordings.add(4, { motions: new Map([[0, motion(2000)]]), rested: [true] });
    expect(recordings.generations).toEqual([4]);
    expect(recordings.bytes).toBe(2000);
    recordings.clear();
    expect(recordings.bytes).toBe(0);
  });
});

describe('export file names', () => {
  it('carry the seed, generation, skeleton and frame rate', () => {
    expect(exportFileName({ seed: 7, generation: 12, skeleton: 2 }, 30, 'bvh')).toBe('standup-seed7-g12-skeleton3-30fps.bvh');
    expect(exportFileName({ seed: 7, generation: 12, skeleton: 2 }, 60, 'glb')).toBe('standup-seed7-g12-skeleton3-60fps.glb');
  });
});

describe('fitness figures', () => {
  it('leave skeletons that never came to rest out of the mean and count them', () => {
    expect(summarizeFitness([0.2, 0.4, 1000, Number.NaN])).toEqual({ best: 0.2, mean: 0.30000000000000004, atRest: 2, neverAtRest: 2 });
    expect(summarizeFitness([1000])).toEqual({ best: null, mean: null, atRest: 0, neverAtRest: 1 });
  });
});

describe("the gene panel's stance shift", () => {
  it('says which way the feet moved and by how much, and nothing when they did not', () => {
    expect(stanceShift(0)).toBe('');
    expect(stanceShift(0.0234)).toBe(
      ' Its stance put the weight over the toes, so both feet stand 2.3 cm further forward than their genes say.',
    );
    expect(stanceShift(-0.061)).toBe(
      ' Its stance put the weight behind the ankles, so both feet stand 6.1 cm further back than their genes say.',
    );
  });
});
