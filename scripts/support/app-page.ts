/**
 * Driving the app through its test hooks: the CodeMirror editor (`.cm-content`), the buttons by
 * accessible name, `canvas#render` and `#render-status` with its data attributes.
 */

import type { Browser, Page } from 'playwright';
import type { RgbaImage } from '../../src/node/png.ts';

export type RenderState = 'idle' | 'rendering' | 'done' | 'stopped' | 'error';

export interface StatusData {
  readonly state: RenderState;
  readonly pass?: string;
  readonly msFirstPass?: string;
  readonly msFirstTile?: string;
  readonly msLastTile?: string;
  readonly msTotal?: string;
  readonly engine?: string;
  readonly sceneMemory?: string;
  readonly frameMemory?: string;
  readonly msCompile?: string;
  readonly msPack?: string;
  readonly msTrace?: string;
  readonly msPaint?: string;
  readonly msPaintWorkers?: string;
  readonly msEstimate?: string;
  readonly trigger?: 'edit' | 'button' | 'key' | 'open';
  readonly revision?: string;
}

/** A fresh page (own storage) on the app at `#scene`, after its opening render has finished. */
export async function openApp(
  browser: Browser,
  baseUrl: string,
  scene: string,
  viewport: { width: number; height: number } = { width: 1400, height: 860 },
): Promise<Page> {
  const context = await browser.newContext({ viewport, acceptDownloads: true });
  const page = await context.newPage();
  page.on('pageerror', (error) => console.error(`page error: ${error.message}`));
  await page.goto(`${baseUrl}#${scene}`);
  await waitForState(page, 'done');
  return page;
}

export const button = (page: Page, name: 'Ray Trace' | 'Stop' | 'Save PNG' | 'Revert') =>
  page.getByRole('button', { name, exact: true });

export async function waitForState(page: Page, state: RenderState, timeout = 60_000): Promise<void> {
  await page.waitForSelector(`#render-status[data-state="${state}"]`, { state: 'attached', timeout });
}

export function status(page: Page): Promise<StatusData> {
  return page.$eval('#render-status', (element) => ({ ...(element as HTMLElement).dataset }) as unknown as StatusData);
}

/** Clicks Ray Trace and waits for the render to finish; returns the status then. */
export async function rayTrace(page: Page): Promise<StatusData> {
  await button(page, 'Ray Trace').click();
  await waitForState(page, 'done');
  return status(page);
}

/** The canvas's RGBA pixels, read with getImageData. */
export async function canvasPixels(page: Page): Promise<RgbaImage> {
  const { width, height, base64 } = await page.$eval('canvas#render', (element) => {
    const canvas = element as HTMLCanvasElement;
    const data = canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data;
    let binary = '';
    for (let i = 0; i < data.length; i += 0x8000) binary += String.fromCharCode(...data.subarray(i, i + 0x8000));
    return { width: canvas.width, height: canvas.height, base64: btoa(binary) };
  });
  return { width, height, data: new Uint8Array(Buffer.from(base64, 'base64')) };
}

/** Replaces the editor's whole text, as typing would (one input). */
export async function setEditorText(page: Page, text: string): Promise<void> {
  await page.locator('.cm-content').click();
  await page.keyboard.press('ControlOrMeta+a');
  await page.keyboard.insertText(text);
}

/** The text of the editor's rendered lines (CodeMirror renders the lines in view). */
export function visibleEditorText(page: Page): Promise<string> {
  return page.$$eval('.cm-content .cm-line', (lines) => lines.map((line) => line.textContent ?? '').join('\n'));
}

/** How many bytes differ between two images of the same size (or -1 when the sizes differ). */
export function differingBytes(a: RgbaImage, b: RgbaImage): number {
  if (a.width !== b.width || a.height !== b.height) return -1;
  let differing = 0;
  for (let i = 0; i < a.data.length; i++) if (a.data[i] !== b.data[i]) differing++;
  return differing;
}
