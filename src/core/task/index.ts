/**
 * Tasks as data (docs/tasks.md): where a get-up starts, what stands around it, where the bursts
 * act and where the boxes of Ψ lie; the shipped tasks by name, and a task read from JSON.
 */
export * from './parse';
export * from './floorSit';
export * from './chair';
export * from './place';
export * from './registry';
export * from './task';
