/** The dock under the 3D view: a row of tabs, each owning one panel element. */
export class Dock {
  private readonly tabs = new Map<string, { button: HTMLButtonElement; panel: HTMLElement }>();
  private readonly shown = new Map<string, () => void>();

  constructor(private readonly nav: HTMLElement, private readonly body: HTMLElement) {}

  add(id: string, label: string): HTMLElement {
    const button = document.createElement('button');
    button.textContent = label;
    button.setAttribute('role', 'tab');
    button.dataset.tab = id;
    const panel = document.createElement('div');
    panel.setAttribute('role', 'tabpanel');
    panel.id = `panel-${id}`;
    button.addEventListener('click', () => this.show(id));
    this.nav.append(button);
    this.body.append(panel);
    this.tabs.set(id, { button, panel });
    if (this.tabs.size === 1) this.show(id);
    else panel.hidden = true;
    return panel;
  }

  show(id: string): void {
    for (const [k, t] of this.tabs) {
      t.panel.hidden = k !== id;
      t.button.setAttribute('aria-selected', String(k === id));
    }
    this.shown.get(id)?.();
  }

  /** Runs `fn` whenever tab `id` is shown (e.g. to draw canvases that have no size while hidden). */
  onShow(id: string, fn: () => void): void {
    this.shown.set(id, fn);
  }
}
