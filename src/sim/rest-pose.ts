/** Actions that hold every actuated joint at its rest angle (the standing pose). */
import type { SpiderModel } from './model.js';

export function restPoseActions(model: SpiderModel): Float64Array {
  return Float64Array.from(model.actuated, (h, j) => (model.restRad[h] - model.jointMid[j]) / model.jointHalf[j]);
}
