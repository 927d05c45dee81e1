/**
 * Export…: the scene as a PNG at 1×, 2×, 4× or a chosen width, with the framing kept (`resizeScene`
 * scales `distscreen` with the size, the rule the CLI's --scale and --width apply), at the scene's
 * own quality or supersampled with `highdef 2` or `4`.
 *
 * The export's scene is built by a language worker of its own from the text as it is when Export
 * is pressed, so the page's language client (and Live) are not disturbed. It is traced by the
 * page's worker pool, which traces one render at a time, so the on-screen render is paused: one
 * still running is stopped (the canvas keeps what it painted) and rendered again when the export
 * ends. The dialog is modal, so no edit can start another render meanwhile; the editor and the
 * image on the page are left as they were.
 */

import { MAX_IMAGE_SIDE, MAX_TRACED_SAMPLES_SIDE, largestWidth, resizedSettings, type ImageResize, type SizedScene } from '../scene-lang/index.ts';
import { sizedSceneOf, type PackedScene } from '../tracer/index.ts';
import type { BrowserPool } from '../workers/browser-pool.ts';
import { RenderCancelled } from '../workers/tile-pool.ts';
import { downloadCanvasPng } from './downloads.ts';
import { LanguageClient } from './language-client.ts';
import { renderOffScreen, type ExportRender } from './export-render.ts';
import './export.css';

/** What the export needs of the page. */
export interface ExportHost {
  /** The text being edited, the path its textures resolve against, and the scene's name (for the file). */
  scene(): { readonly text: string; readonly path: string; readonly name: string };
  /**
   * Stops the on-screen render if one is running and keeps further ones from starting while the
   * export holds the pool; whether one was running.
   */
  pauseRender(): boolean;
  /** The export is over: the renders asked for meanwhile run, or the paused one (`wasRunning`) again. */
  resumeRender(wasRunning: boolean): void;
}

/** Where the dialog stands: the `data-state` test hook of `dialog#export`. */
export type ExportState = 'idle' | 'preparing' | 'rendering' | 'done' | 'stopped' | 'failed';

/** The size radio buttons' values: a scale, or `width` for the width field. */
const SCALES = ['1', '2', '4'] as const;

function part<T extends Element>(root: ParentNode, selector: string): T {
  const found = root.querySelector<T>(selector);
  if (!found) throw new Error(`the export dialog has no ${selector}`);
  return found;
}

export class ExportDialog {
  private readonly width: HTMLInputElement;
  private readonly quality: HTMLSelectElement;
  private readonly summary: HTMLElement;
  private readonly problem: HTMLElement;
  private readonly progress: HTMLProgressElement;
  private readonly progressText: HTMLElement;
  private readonly startButton: HTMLButtonElement;
  private readonly stopButton: HTMLButtonElement;
  /** The settings of the scene last shown on the page, for the preview of sizes and limits. */
  private shown: SizedScene | null = null;
  /** The export under way: its language client while the scene is built, its render once traced. */
  private running: { client: LanguageClient; render: ExportRender | null; stopped: boolean; frame: number } | null = null;

  constructor(
    private readonly dialog: HTMLDialogElement,
    private readonly pool: BrowserPool,
    private readonly host: ExportHost,
  ) {
    this.width = part(dialog, '#export-width');
    this.quality = part(dialog, '#export-quality');
    this.summary = part(dialog, '#export-summary');
    this.problem = part(dialog, '#export-problem');
    this.progress = part(dialog, '#export-progress');
    this.progressText = part(dialog, '#export-progress-text');
    this.startButton = part(dialog, '#export-start');
    this.stopButton = part(dialog, '#export-stop');
    this.width.max = String(MAX_IMAGE_SIDE);
    dialog.addEventListener('input', () => this.preview());
    dialog.addEventListener('change', () => this.preview());
    // Typing in the width field chooses it.
    this.width.addEventListener('focus', () => (this.sizeRadio('width').checked = true));
    this.startButton.addEventListener('click', () => void this.start());
    this.stopButton.addEventListener('click', () => this.stop());
    part(dialog, '.export-close').addEventListener('click', () => dialog.close());
    // Closing the dialog (the × or Escape) stops an export under way.
    dialog.addEventListener('close', () => this.stop());
    // Ctrl/Cmd-Enter renders on the page; while the dialog is open it would take the pool from the export.
    dialog.addEventListener('keydown', (event) => {
      if (event.key === 'Enter' && (event.ctrlKey || event.metaKey)) event.preventDefault();
    });
    this.setState('idle');
  }

  /** The scene the page shows now (its packing), whose size the dialog starts from. */
  sceneShown(packed: PackedScene): void {
    this.shown = sizedSceneOf(packed);
    if (this.dialog.open) this.preview();
  }

  open(): void {
    if (this.dialog.open) return;
    // The width field starts from the scene's own width, unless a width is what was chosen.
    if (this.shown && (this.width.value === '' || !this.sizeRadio('width').checked)) this.width.value = String(this.shown.width);
    this.preview();
    this.dialog.showModal();
  }

  private sizeRadio(value: string): HTMLInputElement {
    return part(this.dialog, `input[name="export-size"][value="${value}"]`);
  }

  /** The size and quality chosen, as a resize. */
  private chosen(): ImageResize {
    const picked = this.dialog.querySelector<HTMLInputElement>('input[name="export-size"]:checked')?.value ?? '1';
    const size = (SCALES as readonly string[]).includes(picked) ? { scale: Number(picked) } : { width: this.width.value.trim() === '' ? NaN : Number(this.width.value) };
    const quality = this.quality.value;
    return quality === 'scene' ? { size } : { size, supersample: Number(quality) };
  }

  /** Shows what the choice makes (size, samples, the widest allowed) or why it cannot be, and enables Export. */
  private preview(): void {
    if (this.running) return;
    const scene = this.shown;
    if (!scene) {
      this.summary.textContent = 'The size is known once the scene has rendered.';
      this.showProblem(null);
      this.startButton.disabled = false;
      return;
    }
    const resize = this.chosen();
    this.part('own-quality').textContent = `The scene’s own (highdef ${scene.supersample})`;
    // sampling middle traces one ray per pixel whatever highdef says: no other quality to offer.
    for (const option of this.quality.options) option.disabled = scene.sampling === 'middle' && option.value !== 'scene';
    if (this.quality.selectedOptions[0]?.disabled) this.quality.value = 'scene';
    const settings = resizedSettings(scene, resize);
    const u = resize.supersample ?? scene.supersample;
    const limit = `at most ${largestWidth(scene, u)} px wide at this quality (sides up to ${MAX_IMAGE_SIDE} px, ${MAX_TRACED_SAMPLES_SIDE}² traced samples)`;
    if ('error' in settings) {
      this.summary.textContent = `From ${scene.width} × ${scene.height} px; ${limit}.`;
      this.showProblem(settings.error);
      this.startButton.disabled = true;
      return;
    }
    this.summary.textContent = `${settings.width} × ${settings.height} px, highdef ${settings.supersample}, from ${scene.width} × ${scene.height}; ${limit}.`;
    this.showProblem(null);
    this.startButton.disabled = false;
  }

  private part(name: string): HTMLElement {
    return part(this.dialog, `[data-part="${name}"]`);
  }

  private showProblem(message: string | null): void {
    this.problem.hidden = message === null;
    this.problem.textContent = message ?? '';
  }

  private setState(state: ExportState, note = ''): void {
    this.dialog.dataset.state = state;
    const busy = state === 'preparing' || state === 'rendering';
    this.startButton.disabled = busy;
    this.stopButton.disabled = !busy;
    for (const control of this.dialog.querySelectorAll<HTMLInputElement | HTMLSelectElement>('fieldset input, select')) control.disabled = busy;
    this.progressText.textContent = note;
  }

  private async start(): Promise<void> {
    if (this.running) return;
    const resize = this.chosen();
    const { text, path, name } = this.host.scene();
    this.showProblem(null);
    this.progress.value = 0;
    this.setState('preparing', 'Preparing the scene…');
    const resume = this.host.pauseRender();
    const client = new LanguageClient({
      onDiagnostics: () => {},
      onFailure: (message) => this.showProblem(message),
      shownText: () => text,
    });
    const running = { client, render: null as ExportRender | null, stopped: false, frame: 0 };
    this.running = running;
    let outcome: [ExportState, string];
    try {
      client.open('export', text, path);
      const compiled = await client.render(resize);
      if (running.stopped) throw new RenderCancelled();
      if (!compiled.packed) {
        const error = compiled.diagnostics.find((d) => d.severity === 'error');
        throw new Error(compiled.sizeProblem ?? `the scene has errors${error ? ` (line ${error.line}: ${error.message})` : ''}; nothing exported`);
      }
      const render = renderOffScreen(this.pool, compiled.packed, (message) => this.showProblem(`A tile failed and is traced again: ${message}`));
      running.render = render;
      this.setState('rendering', 'Rendering…');
      const tick = () => {
        const done = render.progress();
        this.progress.value = done;
        this.progressText.textContent = `Rendering… ${Math.floor(done * 100)}%`;
        running.frame = requestAnimationFrame(tick);
      };
      running.frame = requestAnimationFrame(tick);
      const canvas = await render.done;
      cancelAnimationFrame(running.frame);
      this.progress.value = 1;
      const fileName = `${name}-${canvas.width}x${canvas.height}.png`;
      await downloadCanvasPng(canvas, fileName);
      this.dialog.dataset.size = `${canvas.width}x${canvas.height}`;
      outcome = ['done', `Saved ${fileName} (${canvas.width} × ${canvas.height} px).`];
    } catch (error) {
      cancelAnimationFrame(running.frame);
      if (running.stopped || error instanceof RenderCancelled) outcome = ['stopped', 'Stopped: nothing was saved.'];
      else {
        this.showProblem(String((error as Error)?.message ?? error));
        outcome = ['failed', 'Nothing was saved.'];
      }
    } finally {
      client.close();
      this.running = null;
    }
    this.setState(...outcome);
    this.preview();
    this.host.resumeRender(resume);
  }

  /** Stops the export under way, if any (nothing is saved). */
  private stop(): void {
    const running = this.running;
    if (!running || running.stopped) return;
    running.stopped = true;
    running.render?.cancel();
    // A scene still being built: its answer is dropped (`render` rejects).
    if (!running.render) running.client.close();
  }
}
