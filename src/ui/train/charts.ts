/** Live training charts (uPlot): best, mean and best-ever fitness per generation, and species over time. */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { GenerationRecord } from '../../evolve/train/trainer.js';

const AXIS = { stroke: '#8b949e', grid: { stroke: '#2b323b' } };

export class TrainingCharts {
  private readonly fitness: uPlot;
  private readonly species: uPlot;
  private data: { g: number[]; best: number[]; mean: number[]; ever: number[]; species: number[] } = { g: [], best: [], mean: [], ever: [], species: [] };
  /** Generations drawn so far (the tests read it). */
  count = 0;

  constructor(host: HTMLElement) {
    const a = document.createElement('div');
    a.id = 'fitness-chart';
    const b = document.createElement('div');
    b.id = 'species-chart';
    host.append(a, b);
    this.fitness = new uPlot({
      width: 440, height: 190, title: 'fitness per generation',
      scales: { x: { time: false } },
      axes: [{ ...AXIS, label: 'generation' }, { ...AXIS }],
      series: [{ label: 'gen' }, { label: 'best', stroke: '#ff7a1a', width: 2 }, { label: 'mean', stroke: '#5ab0ff' }, { label: 'best ever', stroke: '#58d68d', dash: [4, 4] }],
    }, [[], [], [], []], a);
    this.species = new uPlot({
      width: 300, height: 190, title: 'species',
      scales: { x: { time: false } },
      axes: [{ ...AXIS, label: 'generation' }, { ...AXIS }],
      series: [{ label: 'gen' }, { label: 'species', stroke: '#c08cff', width: 2 }],
    }, [[], []], b);
  }

  clear(): void {
    this.data = { g: [], best: [], mean: [], ever: [], species: [] };
    this.count = 0;
    this.draw();
  }

  add(r: GenerationRecord): void {
    const d = this.data;
    d.g.push(r.generation); d.best.push(r.best); d.mean.push(r.mean); d.ever.push(r.bestEver); d.species.push(r.species);
    this.count = d.g.length;
    this.draw();
  }

  private draw(): void {
    const d = this.data;
    this.fitness.setData([d.g, d.best, d.mean, d.ever]);
    this.species.setData([d.g, d.species]);
  }
}
