/**
 * The Live checkbox (`#live`): when on, every edit that compiles restarts the render. On by
 * default, and remembered across reloads in localStorage (where storage is blocked it is simply
 * not remembered).
 */

const STORAGE_KEY = 'rt-studio.live';

export interface LiveSetting {
  readonly on: boolean;
}

/**
 * Binds `box` to the remembered setting; read `on` when an edit happens. `onTurnedOn` is called
 * when the user turns Live back on (so that edits made while it was off are rendered then).
 */
export function liveSetting(box: HTMLInputElement, onTurnedOn: () => void = () => {}): LiveSetting {
  box.checked = remembered() ?? true;
  box.addEventListener('change', () => {
    if (box.checked) onTurnedOn();
    try {
      localStorage.setItem(STORAGE_KEY, box.checked ? 'on' : 'off');
    } catch {
      // Storage is full or blocked: the box still works for this page.
    }
  });
  return {
    get on() {
      return box.checked;
    },
  };
}

function remembered(): boolean | null {
  try {
    const value = localStorage.getItem(STORAGE_KEY);
    return value === null ? null : value === 'on';
  } catch {
    return null;
  }
}
