/**
 * The run: the evolution loop that drives a strategy and an evaluator (sections 3-4), the
 * settings and their validation, saved run files, the statistics of many-seed experiments, the
 * fitness figures shown to readers and the errors shown to people.
 */
export * from './engine';
export * from './errors';
export * from './fitnessStats';
export * from './loop';
export * from './motionDiversity';
export * from './runFile';
export * from './settings';
export * from './statistics';
