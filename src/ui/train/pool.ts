/** How many evaluation workers the training worker starts by default. */

/** Cores minus one (the page and the live view keep one), at least one. */
export function defaultWorkerCount(): number {
  return Math.max(1, (navigator.hardwareConcurrency || 2) - 1);
}
