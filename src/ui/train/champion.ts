/** A trained champion as a genome file, stamped with the page's clock. */
import { championFile as championFileAt } from '../../evolve/champion-file.js';
import type { GenomeFile } from '../../evolve/genome-file.js';
import type { Champion, TrainConfig } from '../../evolve/trainer.js';

export function championFile(config: TrainConfig, champion: Champion): GenomeFile {
  return championFileAt(config, champion, new Date().toISOString());
}
