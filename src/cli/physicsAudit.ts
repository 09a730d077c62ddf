/**
 * `npm run physics-audit -- [--task NAME] [--genomes N] [--seeds A..B] [--json] [--workers N] [--engine auto|scalar|simd]`
 * Measures the physical credibility of the model through the real engine: uniform random
 * genomes and the final skeletons of the seeds' default runs, their invariants at every step,
 * standers simulated on for a minute, chest pushes, and the seated start at rest.
 */
import { BURST_CEILING, randomGenome, strongestGenome, noImpulseGenome } from '../core/body';
import type { Genome } from '../core/body';
import { Rng } from '../core/search';
import { burstForSettings, runEvolution } from '../core/run';
import type { HoldReport, InvariantsReport, Probe, PushDirection, PushReport, SeatedReport } from '../physics/audit';
import { ENERGY_RATE_WINDOW, HELD_FOOT_DRIFT, LIMIT_TURN_LARGE, PUSH_DIRECTIONS } from '../physics/audit';
import { probeFreeJointLimits } from '../physics/limitProbe';
import { loadRapier } from '../physics/rapier';
import { PHYSICS } from '../physics/model';
import { createCliEvaluator, defaultWorkerCount, engineFor, poolSetup } from './nodePool';
import type { OptionSpec } from './args';
import { ENGINE_OPTION, describeOptions, parseArgs, parseCount, parseEngineOption, parseSeeds, parseWorkers, runMain } from './args';

const EXTRA: OptionSpec[] = [
  { name: 'genomes', kind: 'value', value: 'integer', default: '200', description: 'uniform random genomes simulated' },
  {
    name: 'seeds',
    kind: 'value',
    value: 'A..B|seed|none',
    default: '1..5',
    description: 'seeds whose default runs give the final skeletons audited ("none": skip them)',
  },
  { name: 'genome-seed', kind: 'value', value: 'integer', default: '1', description: 'seed of the random genomes' },
  { name: 'hold', kind: 'value', value: 'seconds', default: '60', description: 'how long a stander is simulated on with no new impulse' },
  { name: 'json', kind: 'switch', description: 'print the figures as one JSON object' },
  ENGINE_OPTION,
  {
    name: 'workers',
    kind: 'value',
    value: 'integer 1..64',
    default: 'the number of cores',
    description: 'physics worker threads (1 = in-process)',
  },
];
const SETTINGS = ['task', 'strength'];
const USAGE = `usage: npm run physics-audit -- [options]\n${describeOptions(SETTINGS, EXTRA)}`;

/** A stander 3 s after its evaluation ended is pushed on the chest; it must still stand 10 s later. */
const PUSH_IMPULSES = [20, 40] as const;
const PUSH_SETTLE_SECONDS = 3;
const PUSH_AFTER_SECONDS = 10;
/** The seated start with no impulse is watched this long (s). */
const SEATED_SECONDS = 60;

function quantile(values: readonly number[], q: number): number {
  if (!values.length) return NaN;
  const v = [...values].sort((a, b) => a - b);
  const pos = (v.length - 1) * q;
  const lo = Math.floor(pos);
  const hi = Math.ceil(pos);
  return v[lo]! + (v[hi]! - v[lo]!) * (pos - lo);
}

const round = (x: number, digits: number) => Number(x.toFixed(digits));

runMain(USAGE, async () => {
  const args = parseArgs(process.argv.slice(2), SETTINGS, EXTRA);
  const genomeCount = parseCount(args.values.get('genomes'), 'genomes', 200, 0, 100000);
  const seedsRaw = args.values.get('seeds') ?? '1..5';
  const seeds = seedsRaw === 'none' ? [] : parseSeeds(seedsRaw);
  const genomeSeed = parseCount(args.values.get('genome-seed'), 'genome-seed', 1, 0, 0xffffffff);
  const holdSeconds = parseCount(args.values.get('hold'), 'hold', 60, 1, 3600);
  const workers = parseWorkers(args.values.get('workers'), defaultWorkerCount());
  const json = args.switches.has('json');
  const log = (line: string) => {
    if (!json) console.log(line);
  };
  const progress = (what: string, total: number) => (done: number) => {
    if (!json && process.stderr.isTTY) process.stderr.write(`\r${what}: ${done}/${total}${done === total ? '\n' : ''}`);
  };
  const settings = args.settings;
  const burst = burstForSettings(settings, undefined, args.task);
  const engine = engineFor(parseEngineOption(args.values.get('engine')));
  const common = poolSetup(engine, settings, args.task);

  const { evaluator, close } = await createCliEvaluator(workers, common);
  const probe = async <R>(what: string, genomes: readonly Genome[], make: (genome: Genome) => Probe): Promise<R[]> => {
    const reports: R[] = [];
    // In chunks, to show progress on a terminal.
    const chunk = Math.max(1, workers * 8);
    for (let k = 0; k < genomes.length; k += chunk) {
      const part = genomes.slice(k, k + chunk);
      reports.push(...((await evaluator.probe(part.map((genome) => ({ genome, probe: make(genome) })))) as R[]));
      progress(what, genomes.length)(reports.length);
    }
    return reports;
  };

  // The seeds' default runs: their last generation's standers.
  const finalStanders: { seed: number; skeleton: number; genome: Genome; best: boolean }[] = [];
  const finalGenomes: Genome[] = [];
  for (const seed of seeds) {
    const result = await runEvolution({ ...settings, seed }, evaluator, { task: args.task });
    const last = result.genomes[result.genomes.length - 1]!;
    const record = result.history[result.history.length - 1]!;
    last.forEach((genome, i) => {
      finalGenomes.push(genome);
      if (record.fitness[i] === 0) finalStanders.push({ seed, skeleton: i + 1, genome, best: i === record.best - 1 });
    });
    log(
      `seed ${seed}: ${result.solved ? 'solved' : 'not solved'} in ${result.generations} generations, ${record.standing}/${settings.populationSize} standing`,
    );
  }

  const rng = new Rng(genomeSeed);
  const randomGenomes = Array.from({ length: genomeCount }, () => randomGenome(rng, burst));
  const strongest = strongestGenome(burst);
  const evaluations = await probe<InvariantsReport>('evaluations', [...randomGenomes, ...finalGenomes, strongest], () => ({
    kind: 'invariants',
  }));
  const strongestReport = evaluations[evaluations.length - 1]!;
  const random = evaluations.slice(0, randomGenomes.length);
  const randomStanders = randomGenomes.filter((_, i) => random[i]!.fitness === 0);
  const standers = [...randomStanders, ...finalStanders.map((s) => s.genome)];
  const randomStanderNumbers = random.flatMap((e, i) => (e.fitness === 0 ? [i + 1] : []));
  /** Which genome stander k was, in the words of `describeEvaluation`. */
  const describeStander = (k: number): string =>
    k < randomStanders.length
      ? `random genome ${randomStanderNumbers[k]} of genome seed ${genomeSeed}`
      : `seed ${finalStanders[k - randomStanders.length]!.seed}, final skeleton ${finalStanders[k - randomStanders.length]!.skeleton}`;

  const holds = await probe<HoldReport>(`standers held ${holdSeconds} s`, standers, () => ({ kind: 'hold', seconds: holdSeconds }));
  const isHeld = (h: HoldReport) => h.fitness === 0 && h.footDriftM < HELD_FOOT_DRIFT;
  const held = holds.filter(isHeld).length;
  const notHeld = holds.flatMap((h, k) =>
    isHeld(h)
      ? []
      : [{ genome: describeStander(k), footDriftM: round(h.footDriftM, 4), pastHeldAtS: h.footDriftPastHeldAtS, fell: h.fitness !== 0 }],
  );

  // Pushes: the best stander of each seed's last generation (else every random stander).
  const pushed = finalStanders.filter((s) => s.best).map((s) => s.genome);
  const pushSet = pushed.length ? pushed : randomStanders;
  const directions = Object.keys(PUSH_DIRECTIONS) as PushDirection[];
  const pushCounts: Record<string, Record<string, number>> = {};
  for (const impulse of PUSH_IMPULSES) {
    pushCounts[impulse] = {};
    for (const direction of directions) {
      const reports = await probe<PushReport>(`pushes of ${impulse} N s ${direction}`, pushSet, () => ({
        kind: 'push',
        impulse,
        direction,
        settle: PUSH_SETTLE_SECONDS,
        after: PUSH_AFTER_SECONDS,
      }));
      pushCounts[impulse]![direction] = reports.filter((r) => r.fitness === 0).length;
    }
  }

  const [seated] = await probe<SeatedReport>('seated start', [noImpulseGenome(burst)], () => ({ kind: 'seated', seconds: SEATED_SECONDS }));
  close();
  const freeJoint = probeFreeJointLimits(await loadRapier(engine));
  const separations = evaluations.map((e) => e.maxJointSeparationM);
  const worstIndex = (figure: (e: InvariantsReport) => number) =>
    evaluations.reduce((w, e, i) => (figure(e) > figure(evaluations[w]!) ? i : w), 0);
  const worstSeparationIndex = worstIndex((e) => e.maxJointSeparationM);
  const worstSeparation = evaluations[worstSeparationIndex]!;
  const worstLimitIndex = worstIndex((e) => e.maxLimitOvershootRad);
  const worstLimit = evaluations[worstLimitIndex]!;
  /** Which genome evaluation i was: a random one, a seed's final skeleton or the strongest. */
  const describeEvaluation = (i: number): string => {
    if (i < randomGenomes.length) return `random genome ${i + 1} of genome seed ${genomeSeed}`;
    if (i < randomGenomes.length + finalGenomes.length) {
      const k = i - randomGenomes.length;
      return `seed ${seeds[Math.floor(k / settings.populationSize)]}, final skeleton ${(k % settings.populationSize) + 1}`;
    }
    return 'every impulse at its upper bound';
  };
  const hips = random.map((e) => e.peakHipHeightM);
  const reflexStarted = random.filter((e) => e.reflexStartedAirborne !== null);
  const figures = {
    engine,
    task: settings.task,
    genomes: genomeCount,
    seeds: seeds.length ? `${seeds[0]}..${seeds[seeds.length - 1]}` : null,
    standersHeld: held,
    standers: standers.length,
    holdSeconds,
    maxFootDriftM: round(Math.max(0, ...holds.map((h) => h.footDriftM)), 4),
    notHeld,
    maxStandingSoleDepthM: round(Math.max(0, ...holds.filter((h) => h.fitness === 0).map((h) => h.soleDepthM)), 4),
    pushes: Object.fromEntries(
      PUSH_IMPULSES.map((impulse) => [
        String(impulse),
        Object.fromEntries(directions.map((d) => [d, pushSet.length > 0 && pushCounts[impulse]![d] === pushSet.length])),
      ]),
    ),
    pushCounts,
    pushedStanders: pushSet.length,
    maxEnergyGainJ: round(Math.max(0, ...evaluations.map((e) => e.maxEnergyGainJ)), 1),
    maxJointSeparationM: round(Math.max(0, ...separations), 4),
    p90JointSeparationM: round(quantile(separations, 0.9), 4),
    maxJointSeparationAt: worstSeparation.maxJointSeparationAt && {
      ...worstSeparation.maxJointSeparationAt,
      genome: describeEvaluation(worstSeparationIndex),
    },
    jointSeparationsOver5Cm: separations.filter((m) => m > 0.05).length,
    maxLimitOvershootDeg: round((worstLimit.maxLimitOvershootRad * 180) / Math.PI, 2),
    maxLimitOvershootAt: worstLimit.maxLimitOvershootAt && {
      ...worstLimit.maxLimitOvershootAt,
      genome: describeEvaluation(worstLimitIndex),
    },
    limitOvershootsOver5Deg: evaluations.filter((e) => e.maxLimitOvershootRad > (5 * Math.PI) / 180).length,
    // Away from half a turn, where the engine's per-axis limits hold (src/physics/limitProbe.ts).
    limitTurnLargeDeg: round((LIMIT_TURN_LARGE * 180) / Math.PI, 0),
    maxLimitOvershootTurnedLessDeg: round((Math.max(0, ...evaluations.map((e) => e.maxLimitOvershootTurnedLessRad)) * 180) / Math.PI, 2),
    maxStanderLimitOvershootDeg: round(
      (Math.max(0, ...evaluations.filter((e) => e.fitness === 0).map((e) => e.maxLimitOvershootRad)) * 180) / Math.PI,
      2,
    ),
    freeJointLimits: {
      joint: freeJoint.joint,
      fromHangingDeg: round(freeJoint.fromHangingDeg, 2),
      fromRaisedDeg: round(freeJoint.fromRaisedDeg, 2),
      raisedTurnedDeg: round(freeJoint.raisedRotationDeg, 0),
      inItsFrameFromHangingDeg: round(freeJoint.inItsFrame.fromHangingDeg, 2),
      inItsFrameFromRaisedDeg: round(freeJoint.inItsFrame.fromRaisedDeg, 2),
    },
    maxPenetrationM: round(Math.max(0, ...evaluations.map((e) => e.maxPenetrationM)), 4),
    peakHipHeightM: { median: round(quantile(hips, 0.5), 3), p95: round(quantile(hips, 0.95), 3), max: round(Math.max(0, ...hips), 3) },
    strongestBurstHipHeightM: round(strongestReport.peakHipHeightM, 3),
    peakHeightM: round(Math.max(0, ...evaluations.map((e) => e.peakHeightM)), 3),
    // The longest fall: how far any body's centre went from its seat (the page's row lanes must hold it).
    reachM: {
      front: round(Math.max(0, ...evaluations.map((e) => e.reachM.front)), 3),
      back: round(Math.max(0, ...evaluations.map((e) => e.reachM.back)), 3),
      side: round(Math.max(0, ...evaluations.map((e) => e.reachM.side)), 3),
    },
    burstCeilingM: BURST_CEILING,
    reflexAirborne: reflexStarted.filter((e) => e.reflexStartedAirborne).length,
    reflexStarted: reflexStarted.length,
    randomStanders: randomStanders.length,
    timeouts: evaluations.filter((e) => e.status !== 'rest').length,
    peakMotorPowerBoundW: round(Math.max(0, ...evaluations.map((e) => e.peakMotorPowerBoundW)), 0),
    peakEnergyRateW: round(Math.max(0, ...evaluations.map((e) => e.peakEnergyRateW)), 0),
    personPeakPowerW: round(PHYSICS.muscle.peakPowerW, 0),
    seatedDriftM: round(seated!.driftM, 4),
    seatedEnergyGainJ: round(seated!.energyGainJ, 4),
  };
  if (json) {
    console.log(JSON.stringify(figures));
    return;
  }
  const mm = (m: number) => `${(m * 1000).toFixed(1)} mm`;
  const where = (at: { joint: string; phase: string; seconds: number; genome: string } | null) =>
    at ? ` (${at.joint}, ${at.phase}, at ${at.seconds.toFixed(2)} s, ${at.genome})` : '';
  console.log(
    `\nphysics audit (${engine}): ${genomeCount} uniform random genomes (genome seed ${genomeSeed}) and the last generation of seeds ${figures.seeds ?? 'none'}`,
  );
  console.log(
    `standers held for ${holdSeconds} s (Ψ = 0 at the end, feet moved < ${mm(HELD_FOOT_DRIFT)}): ${held}/${standers.length}; largest foot drift ${mm(figures.maxFootDriftM)}; deepest standing sole ${mm(figures.maxStandingSoleDepthM)}`,
  );
  for (const h of notHeld)
    console.log(
      `  not held: ${h.genome}: ${h.fell ? 'fell' : 'stood'}, feet moved ${mm(h.footDriftM)}${h.pastHeldAtS === null ? '' : `, past ${mm(HELD_FOOT_DRIFT)} at ${h.pastHeldAtS.toFixed(1)} s`}`,
    );
  console.log(
    `chest pushes ${PUSH_SETTLE_SECONDS} s after the evaluation, still standing ${PUSH_AFTER_SECONDS} s later (of ${pushSet.length} standers):`,
  );
  for (const impulse of PUSH_IMPULSES)
    console.log(`  ${impulse} N s: ${directions.map((d) => `${d} ${pushCounts[impulse]![d]}/${pushSet.length}`).join(', ')}`);
  console.log(`largest one-step energy gain after the last impulse: ${figures.maxEnergyGainJ} J`);
  console.log(
    `peak mechanical power of the muscles: at most ${figures.peakMotorPowerBoundW} W (the governor's bound, Σ cap × shortening speed), at least ${figures.peakEnergyRateW} W (energy gained over ${ENERGY_RATE_WINDOW} s after the last impulse); a person's peak: ${figures.personPeakPowerW} W (Sayers et al. 1999, 40 cm jump)`,
  );
  console.log(
    `joint separation (each evaluation's largest): largest ${mm(figures.maxJointSeparationM)}${where(figures.maxJointSeparationAt)}, 90th percentile ${mm(figures.p90JointSeparationM)}; evaluations past 5 cm: ${figures.jointSeparationsOver5Cm}`,
  );
  const at = figures.maxLimitOvershootAt;
  console.log(
    `largest joint-limit overshoot: ${figures.maxLimitOvershootDeg}°${at ? ` (${at.joint} ${at.axis} past its ${at.end}, ${at.phase}, at ${at.seconds.toFixed(2)} s, the joint turned ${((at.turnedRad * 180) / Math.PI).toFixed(0)}° from its zero pose, ${at.genome})` : ''}; evaluations past 5°: ${figures.limitOvershootsOver5Deg}`,
  );
  console.log(
    `  of joints turned less than ${figures.limitTurnLargeDeg}°: ${figures.maxLimitOvershootTurnedLessDeg}°; of evaluations that stood: ${figures.maxStanderLimitOvershootDeg}°`,
  );
  const free = figures.freeJointLimits;
  console.log(
    `  the engine alone (${free.joint}'s limits on two free bodies, spun at 10 rad/s), measured from the zero pose: ${free.fromHangingDeg}° past a limit from the hanging arm, ${free.fromRaisedDeg}° from the raised arm (turned ${free.raisedTurnedDeg}°); from the joint's frame, as the model has it: ${free.inItsFrameFromHangingDeg}° and ${free.inItsFrameFromRaisedDeg}°`,
  );
  console.log(`deepest ground penetration: ${mm(figures.maxPenetrationM)}`);
  console.log(
    `peak hip height of random genomes: median ${figures.peakHipHeightM.median} m, 95th percentile ${figures.peakHipHeightM.p95} m, max ${figures.peakHipHeightM.max} m; every impulse at its upper bound: ${figures.strongestBurstHipHeightM} m`,
  );
  console.log(`highest point of any skeleton: ${figures.peakHeightM} m (the page frames up to ${BURST_CEILING} m)`);
  console.log(
    `farthest any body centre went from the seat (the world origin): ${figures.reachM.front} m forward, ${figures.reachM.back} m back, ${figures.reachM.side} m to a side (the page's rows are lanes of 4.0 m)`,
  );
  console.log(
    `reflex started with no foot on the ground: ${figures.reflexAirborne} of ${figures.reflexStarted} random genomes whose reflex started`,
  );
  console.log(
    `random genomes standing: ${figures.randomStanders}/${genomeCount}; evaluations that never came to rest: ${figures.timeouts}`,
  );
  console.log(
    `seated start, 60 s of zero impulses: largest body drift ${mm(figures.seatedDriftM)}, potential energy rise ${figures.seatedEnergyGainJ} J`,
  );
});
