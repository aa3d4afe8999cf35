/**
 * Keyboard driving: W / Up walk, S / Down / Space stand, A / Left and D / Right
 * turn (only when a turning controller is loaded), R holds the rest pose (no genome). A switch holds until the next
 * key, as in the paper's experiment. Keys typed into form fields are left alone.
 */
const BINDINGS: Record<string, string> = {
  KeyW: 'walk', ArrowUp: 'walk',
  KeyS: 'stand', ArrowDown: 'stand', Space: 'stand',
  KeyA: 'turn_left', ArrowLeft: 'turn_left',
  KeyD: 'turn_right', ArrowRight: 'turn_right',
  KeyR: 'rest',
};

export function controllerForKey(code: string): string | null {
  return BINDINGS[code] ?? null;
}

export function bindDriveKeys(loaded: () => readonly string[], use: (name: string) => void): void {
  window.addEventListener('keydown', (e) => {
    if (e.repeat || e.ctrlKey || e.metaKey || e.altKey) return;
    const t = e.target as HTMLElement | null;
    if (t && (t.isContentEditable || ['INPUT', 'SELECT', 'TEXTAREA'].includes(t.tagName))) return;
    const name = controllerForKey(e.code);
    if (!name || (name !== 'rest' && !loaded().includes(name))) return;
    e.preventDefault(); // Space and the arrows would otherwise scroll the dock
    use(name);
  });
}
