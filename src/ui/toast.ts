/** Short messages at the top of the page: errors stay until clicked, notices fade after a few seconds. */
export function toast(message: string, kind: 'info' | 'error' = 'info'): void {
  const host = document.getElementById('toasts');
  if (!host) return;
  const el = document.createElement('div');
  el.className = `toast ${kind}`;
  el.dataset.kind = kind;
  el.textContent = message;
  el.title = 'click to dismiss';
  el.addEventListener('click', () => el.remove());
  host.append(el);
  if (kind === 'info') setTimeout(() => el.remove(), 4000);
  else setTimeout(() => el.remove(), 20000);
}

export function errorText(err: unknown): string {
  return err instanceof Error ? err.message : String(err);
}
