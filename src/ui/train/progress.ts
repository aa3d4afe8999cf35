/** A labelled progress bar with an ETA. */
export class ProgressBar {
  readonly el = document.createElement('div');
  private readonly fill = document.createElement('div');
  private readonly left = document.createElement('span');
  private readonly right = document.createElement('span');

  constructor(name: string) {
    this.el.className = 'progress';
    this.el.dataset.bar = name;
    const bar = document.createElement('div');
    bar.className = 'bar';
    bar.append(this.fill);
    const label = document.createElement('div');
    label.className = 'label';
    label.append(this.left, this.right);
    this.el.append(label, bar);
    this.set(0, `${name}: not started`, NaN);
  }

  set(fraction: number, text: string, etaText: string | number): void {
    this.fill.style.width = `${Math.round(Math.max(0, Math.min(1, fraction)) * 1000) / 10}%`;
    this.left.textContent = text;
    this.right.textContent = typeof etaText === 'number' ? '' : `ETA ${etaText}`;
  }
}

export function formatDuration(s: number): string {
  if (!Number.isFinite(s)) return '…';
  if (s < 60) return `${Math.ceil(s)} s`;
  if (s < 3600) return `${Math.floor(s / 60)} min ${Math.round(s % 60)} s`;
  return `${Math.floor(s / 3600)} h ${Math.round((s % 3600) / 60)} min`;
}
