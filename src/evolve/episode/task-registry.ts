/**
 * The tasks a controller can be trained for, and the versions of the rules that score them (the
 * trackers themselves are in tasks.ts). Kept apart so that what only needs a task's name or
 * its rules version (controller kinds, the genome file schema, the worker protocol) does not
 * load the trackers.
 *
 * Rules versions. A genome file records the version of the rules in tasks.ts that
 * measured its fitness (`fitness.rules`), so a replay scores it the same way:
 *   1  session 1: no leap rule (those files name it, e.g. docs/data/session1-walker.json);
 *   2  leap windows earn nothing (walk and turn). Files without the field are version 2.
 *   3  a leap is a window whose sternum rose above max(LEAP_FACTOR x its start, LEAP_HEIGHT):
 *      in the original's insertion order the prepared spider sits at 0.93 and stands tall at
 *      1.5-2.0 on its own legs (measured), which version 2 counted as a leap in nearly every
 *      window; and with a stall stop an episode also ends once the motor outputs go flat (episode.ts).
 *   4  walking is measured in the frame of the heading the candidate starts with (its first
 *      tick's yaw): forward is the way the spider faces when it takes over, as a person's W
 *      means on the page (input rule 2 gives the controller that frame too). Before, forward
 *      was the world's +z, which after a turner's lead-in can be sideways or backward. From the
 *      prepared pose the two differ only by the start noise's yaw. walk_after_stand too: its
 *      walk and its start response (forward speed above 0.5 and 1.5) in that frame.
 *   5  walk_steer commands a turn by holding the heading input at +-STEER_LEAD (steer-task.ts),
 *      beyond the +-HEADING_RANGE a real heading error can show, instead of turning the heading
 *      frame at STEER_RATE (which only saturates the input at what any large error shows).
 *      The other tasks score as in version 4.
 *
 * stop_after_walk (session 23) is a task of its own, not a rules change: no file scored before it
 * names it, so every older file replays as recorded under the version it names.
 */

export const TASKS = ['walk', 'stand', 'turn_left', 'turn_right', 'stand_after_walk', 'walk_after_stand', 'walk_steer', 'stop_after_walk'] as const;
export type TaskName = (typeof TASKS)[number];
export type BaseTask = 'walk' | 'stand' | 'turn_left' | 'turn_right';

/** The controller kind a task trains (its substrate, oscillator and NEAT preset): the *_after_* tasks train a stander / walker, walk_steer a walker. */
export function baseTask(task: TaskName): BaseTask {
  if (task === 'stand_after_walk' || task === 'stop_after_walk') return 'stand';
  if (task === 'walk_after_stand' || task === 'walk_steer') return 'walk';
  return task;
}

/** A lead-in task (the *_after_* tasks) takes over from another controller: the base task of that one; null for the others. */
export function takesOverFrom(task: TaskName): BaseTask | null {
  if (task === 'stand_after_walk' || task === 'stop_after_walk') return 'walk';
  if (task === 'walk_after_stand') return 'stand';
  return null;
}

export function isTaskName(s: unknown): s is TaskName {
  return typeof s === 'string' && (TASKS as readonly string[]).includes(s);
}

/** The rules every new evaluation uses (see the header). */
export const TASK_RULES = 5;
/** Rules versions a file or request may name. */
export const TASK_RULES_VERSIONS = [1, 2, 3, 4, 5] as const;
export type TaskRules = (typeof TASK_RULES_VERSIONS)[number];
/** The rules of a genome file that records none: the field came with version 2. */
export const TASK_RULES_WHEN_ABSENT: TaskRules = 2;

export function isTaskRules(n: unknown): n is TaskRules {
  return typeof n === 'number' && (TASK_RULES_VERSIONS as readonly number[]).includes(n);
}
