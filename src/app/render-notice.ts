/**
 * A notice about one render ("This render will take about 10 s …") that lasts as long as that
 * render: it goes when the render ends (done, stopped, failed or refused) or another one starts,
 * so it never sits under a finished image or a scene that rendered in a blink.
 */

export class RenderNotice {
  private shown: HTMLElement | null = null;

  /** `notice` is about the render now starting (any notice of an earlier render goes). */
  show(notice: HTMLElement): void {
    if (this.shown !== notice) this.end();
    this.shown = notice;
  }

  /** The render it was about ended, or another started: the notice goes. */
  end(): void {
    this.shown?.remove();
    this.shown = null;
  }
}
