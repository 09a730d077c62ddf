/**
 * Every task the program ships, registered by name as data (as the strategies are, in
 * src/core/search/registry.ts): adding a task is its own file and one line in TASKS.
 */
import { CHAIR } from './chair';
import { FLOOR_SIT } from './floorSit';
import type { Task } from './task';

export const TASKS = {
  'floor-sit': FLOOR_SIT,
  chair: CHAIR,
} as const satisfies Readonly<Record<string, Task>>;

export type TaskName = keyof typeof TASKS;
export const TASK_NAMES = Object.keys(TASKS) as TaskName[];
export const DEFAULT_TASK: TaskName = 'floor-sit';

export function isTaskName(name: unknown): name is TaskName {
  return typeof name === 'string' && Object.hasOwn(TASKS, name);
}

/** The registered task `name`; an unknown name is an Error that lists the known ones. */
export function taskByName(name: string): Task {
  if (!isTaskName(name)) throw new Error(`unknown task "${name}"; this program has ${TASK_NAMES.join(', ')}`);
  return TASKS[name];
}
