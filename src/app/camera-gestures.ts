/**
 * Moving the camera and items by hand on the image. A drag orbits the eye about the picked item's
 * centre (the cursor in its block), else the point under the pointer (the probe's hit, else a
 * point as far ahead as the scene's origin); Shift-drag or
 * the middle button pans; the wheel (and a touch pad's pinch, which Chromium sends as a wheel
 * with Ctrl) dollies and its sideways scroll turns; one finger orbits and two pan and pinch.
 * Alt-drag on an item moves it (a group copy: its `group` block) in the plane facing the eye.
 *
 * Each frame of a gesture is the text with the `eye` block's `coords` and `rot` (or the item's
 * `coords`) rewritten, rendered through the usual path but not put in the editor (`TextPreview`):
 * its text and undo history change once, at the gesture's end, by one transaction. A new frame waits for the previous one's 32-pass (or 150 ms), so the image keeps
 * up with the pointer instead of restarting renders it never shows.
 */

import type { Text } from '@codemirror/state';
import type { EditorView } from '@codemirror/view';
import type { SceneAst } from '../scene-lang/ast.ts';
import { distscreenOf, imageSize, probePixel } from '../tracer/index.ts';
import { depthOf, dolly, moveFacing, orbit, pan, type Camera, type Vec3 } from './camera-math.ts';
import type { CanvasPicker } from './canvas-picker.ts';
import type { DocumentParses } from './document-parse.ts';
import type { TextPreview } from './text-preview.ts';
import { COORD_DECIMALS, blockAt, cameraOf, eyeEdits, formatVec3, lastEntry, setKey, type TextEdit } from './scene-text-edit.ts';
import './camera-gestures.css';

/** What a pointer gesture does. */
export type GestureKind = 'orbit' | 'pan' | 'dolly' | 'move';

/** Pixels a pointer must travel before a press becomes a drag (less is a click, which picks). */
const DRAG_THRESHOLD_PX = 4;
/** A wheel burst ends this long after its last event: one burst is one undoable edit. */
const WHEEL_IDLE_MS = 300;
/** The longest a frame waits for the previous view's 32-pass before the next view is sent (a view that never shows, as after an error, must not stall the drag). */
const FRAME_WAIT_MS = 1000;
/** Dolly factor per wheel pixel: 100 px (one notch) brings the eye about 10% nearer. */
const DOLLY_PER_PIXEL = 0.001;

/** One running gesture: the text it started from and what it has done so far. */
interface Gesture {
  readonly kind: GestureKind;
  readonly base: Text;
  readonly ast: SceneAst;
  readonly camera: Camera;
  readonly distscreen: number;
  readonly imageWidth: number;
  readonly pivot: Vec3;
  /** Move: the block whose coords change, its coords, and how a world move maps to them. */
  readonly target?: { readonly blockFrom: number; readonly coords: Vec3; readonly scale: number };
  yaw: number;
  pitch: number;
  panX: number;
  panY: number;
  /** The dolly's distance factor, multiplied up over the gesture. */
  factor: number;
  /** The revision the last frame made, and when it was sent. */
  revision: number;
  sentAt: number;
  pending: boolean;
}

/** What the gestures move and where their frames go. */
export interface CameraGestureHost {
  readonly view: EditorView;
  readonly picker: CanvasPicker;
  /** Renders the frames, and writes the gesture's end into the editor. */
  readonly preview: TextPreview;
  /** The editor's text parsed, kept per document (a gesture's start reads it). */
  readonly parses: DocumentParses;
}

export class CameraGestures {
  private gesture: Gesture | null = null;
  /** Pointers down on the canvas, by id: where each started and is now. */
  private readonly pointers = new Map<number, { x: number; y: number; startX: number; startY: number }>();
  private pressed: { kind: GestureKind; x: number; y: number; id: number } | null = null;
  private wheelTimer: ReturnType<typeof setTimeout> | null = null;
  private frame = 0;
  /** Touch: the two fingers' distance and centre when the second came down. */
  private pinch: { distance: number; x: number; y: number; factor: number; panX: number; panY: number } | null = null;

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly status: HTMLElement,
    private readonly host: CameraGestureHost,
  ) {
    canvas.classList.add('camera-gestures');
    canvas.addEventListener('pointerdown', (event) => this.down(event));
    canvas.addEventListener('pointermove', (event) => this.move(event));
    canvas.addEventListener('pointerup', (event) => this.up(event));
    canvas.addEventListener('pointercancel', (event) => this.up(event));
    canvas.addEventListener('wheel', (event) => this.wheel(event), { passive: false });
    // The middle button's auto-scroll would take over the pointer.
    canvas.addEventListener('mousedown', (event) => event.button === 1 && event.preventDefault());
    canvas.addEventListener('contextmenu', (event) => this.gesture && event.preventDefault());
  }

  private down(event: PointerEvent): void {
    if (event.button !== 0 && event.button !== 1) return;
    this.pointers.set(event.pointerId, { x: event.clientX, y: event.clientY, startX: event.clientX, startY: event.clientY });
    if (this.pointers.size === 2 && event.pointerType === 'touch') {
      // A second finger: the one-finger orbit (if it began) ends, and the two pan and pinch.
      this.finish();
      this.pressed = null;
      const [a, b] = [...this.pointers.values()];
      this.pinch = { distance: Math.hypot(a.x - b.x, a.y - b.y), x: (a.x + b.x) / 2, y: (a.y + b.y) / 2, factor: 1, panX: 0, panY: 0 };
      this.begin('pan', this.pinch.x, this.pinch.y);
      return;
    }
    if (this.pointers.size > 1) return;
    const kind: GestureKind = event.altKey ? 'move' : event.shiftKey || event.button === 1 ? 'pan' : 'orbit';
    this.pressed = { kind, x: event.clientX, y: event.clientY, id: event.pointerId };
    this.canvas.setPointerCapture?.(event.pointerId);
  }

  private move(event: PointerEvent): void {
    const pointer = this.pointers.get(event.pointerId);
    if (!pointer) return;
    pointer.x = event.clientX;
    pointer.y = event.clientY;
    if (this.pinch && this.pointers.size === 2) {
      const [a, b] = [...this.pointers.values()];
      const distance = Math.hypot(a.x - b.x, a.y - b.y);
      const scale = this.toImage();
      const gesture = this.gesture;
      if (!gesture) return;
      gesture.panX = ((a.x + b.x) / 2 - this.pinch.x) * scale;
      gesture.panY = ((a.y + b.y) / 2 - this.pinch.y) * scale;
      gesture.factor = distance > 0 ? this.pinch.distance / distance : 1;
      this.schedule();
      return;
    }
    const pressed = this.pressed;
    if (!pressed || pressed.id !== event.pointerId) return;
    const dx = event.clientX - pressed.x, dy = event.clientY - pressed.y;
    if (!this.gesture) {
      if (Math.hypot(dx, dy) < DRAG_THRESHOLD_PX) return;
      if (!this.begin(pressed.kind, pressed.x, pressed.y)) {
        this.pressed = null;
        return;
      }
    }
    const gesture = this.gesture!;
    const scale = this.toImage();
    if (gesture.kind === 'orbit') {
      // Half a turn across the image's width, grabbing the scene: a drag right turns it right.
      const degreesPerPixel = 180 / gesture.imageWidth;
      gesture.yaw = -dx * scale * degreesPerPixel;
      gesture.pitch = dy * scale * degreesPerPixel;
    } else {
      gesture.panX = dx * scale;
      gesture.panY = dy * scale;
    }
    this.schedule();
  }

  private up(event: PointerEvent): void {
    if (!this.pointers.delete(event.pointerId)) return;
    if (this.pinch) {
      if (this.pointers.size < 2) {
        this.pinch = null;
        this.finish();
        this.pointers.clear();
      }
      return;
    }
    this.pressed = null;
    if (!this.gesture) return;
    // The click that follows the drag's release must not pick.
    const swallow = (click: MouseEvent) => click.stopImmediatePropagation();
    window.addEventListener('click', swallow, { capture: true, once: true });
    setTimeout(() => window.removeEventListener('click', swallow, { capture: true }), 50);
    this.finish();
  }

  private wheel(event: WheelEvent): void {
    if (!this.gesture && !this.begin('dolly', event.clientX, event.clientY)) return;
    event.preventDefault();
    const gesture = this.gesture!;
    if (gesture.kind !== 'dolly') return;
    // Lines and pages are turned into pixels as browsers scroll them.
    const unit = event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1;
    // A pinch (Ctrl + wheel in Chromium) moves in smaller steps than a wheel's notches.
    const speed = event.ctrlKey ? 10 * DOLLY_PER_PIXEL : DOLLY_PER_PIXEL;
    gesture.factor *= Math.exp(event.deltaY * unit * speed);
    gesture.yaw += -event.deltaX * unit * (180 / gesture.imageWidth) * this.toImage();
    this.schedule();
    if (this.wheelTimer) clearTimeout(this.wheelTimer);
    this.wheelTimer = setTimeout(() => {
      this.wheelTimer = null;
      this.finish();
    }, WHEEL_IDLE_MS);
  }

  /** Image pixels per CSS pixel of the canvas as shown. */
  private toImage(): number {
    const shown = this.canvas.getBoundingClientRect();
    return shown.width > 0 ? this.canvas.width / shown.width : 1;
  }

  /** Starts a gesture at a client position; false when there is nothing to move (no image, no item). */
  private begin(kind: GestureKind, clientX: number, clientY: number): boolean {
    const scene = this.host.picker.shownScene;
    if (!scene) return false;
    const { width, height } = imageSize(scene.packed);
    if (this.canvas.width !== width || this.canvas.height !== height) return false;
    const shown = this.canvas.getBoundingClientRect();
    const x = Math.floor(((clientX - shown.left) * width) / shown.width);
    const y = Math.floor(((clientY - shown.top) * height) / shown.height);
    const inside = x >= 0 && y >= 0 && x < width && y < height;
    const base = this.host.view.state.doc;
    const ast = this.host.parses.of(base).ast;
    const camera = cameraOf(ast);
    const hit = inside ? probePixel(scene.packed, x, y) : null;
    let target: Gesture['target'];
    if (kind === 'move') {
      if (!hit) return false;
      const blocks = this.host.picker.blocksOf(hit.item);
      const from = blocks.groupFrom >= 0 ? blocks.groupFrom : blocks.from;
      const block = blockAt(ast, from);
      if (!block) return false;
      const coords = lastEntry(block, 'coords');
      const scale = block.name === 'group' ? (lastEntry(block, 'size_mul')?.numbers[0] ?? 1) : 1;
      target = {
        blockFrom: block.nameSpan.from,
        coords: coords?.valid && coords.numbers.length === 3 ? [coords.numbers[0], coords.numbers[1], coords.numbers[2]] : [0, 0, 0],
        scale: scale || 1,
      };
    }
    // An orbit turns about the picked item's centre (the cursor in an ungrouped item's block,
    // where picking puts it), else the point under the pointer; without a hit, about the point
    // ahead as far as the world's origin (or 500 units).
    const originDepth = depthOf(camera, [0, 0, 0]);
    const fallbackDepth = originDepth > 1 ? originDepth : 500;
    const picked = kind === 'orbit' ? pickedCentre(ast, this.host.view.state.selection.main.head) : null;
    const pivot: Vec3 = picked ?? (hit ? [hit.point[0], hit.point[1], hit.point[2]] : pointAhead(camera, fallbackDepth));
    this.host.preview.begin();
    this.gesture = {
      kind,
      base,
      ast,
      camera,
      distscreen: distscreenOf(scene.packed),
      imageWidth: width,
      pivot,
      target,
      yaw: 0,
      pitch: 0,
      panX: 0,
      panY: 0,
      factor: 1,
      revision: -1,
      sentAt: 0,
      pending: false,
    };
    this.status.dataset.drag = kind;
    return true;
  }

  /** Asks for a frame: at the next animation frame, once the last view's 32-pass is on the canvas. */
  private schedule(): void {
    const gesture = this.gesture;
    if (!gesture) return;
    gesture.pending = true;
    this.frame ||= requestAnimationFrame(() => this.tick());
  }

  private tick(): void {
    this.frame = 0;
    const gesture = this.gesture;
    if (!gesture || !gesture.pending) return;
    const shown = Number(this.status.dataset.revision ?? -1) >= gesture.revision && this.status.dataset.msFirstPass !== undefined;
    const refused = this.status.dataset.state === 'error' || this.status.dataset.state === 'idle';
    if (gesture.revision >= 0 && !shown && !refused && performance.now() - gesture.sentAt < FRAME_WAIT_MS) {
      this.frame = requestAnimationFrame(() => this.tick());
      return;
    }
    gesture.pending = false;
    this.apply(gesture, false);
  }

  /** The edits of `base` that the gesture's state stands for. */
  private editsOf(gesture: Gesture): TextEdit[] {
    const text = gesture.base.toString();
    if (gesture.kind === 'move') {
      const target = gesture.target!;
      const moved = moveFacing(gesture.camera, gesture.pivot, gesture.panX, gesture.panY, gesture.distscreen);
      const coords = target.coords.map((c, i) => c + (moved[i] - gesture.pivot[i]) / target.scale) as unknown as Vec3;
      const block = blockAt(gesture.ast, target.blockFrom)!;
      return [setKey(text, block, 'coords', formatVec3(coords, COORD_DECIMALS))];
    }
    const depth = Math.max(depthOf(gesture.camera, gesture.pivot), 1e-3);
    let camera = orbit(gesture.camera, gesture.pivot, gesture.yaw, gesture.pitch);
    camera = pan(camera, gesture.panX, gesture.panY, depth, gesture.distscreen);
    camera = dolly(camera, depth, gesture.factor);
    return eyeEdits(text, gesture.ast, camera);
  }

  /** Renders the gesture's state (a frame), or (`final`) writes it into the editor as one undoable edit. */
  private apply(gesture: Gesture, final: boolean): void {
    if (final) {
      this.host.preview.commit(`move.${gesture.kind}`, this.editsOf(gesture));
      return;
    }
    const revision = this.host.preview.step(this.editsOf(gesture));
    if (revision < 0) return;
    gesture.revision = revision;
    gesture.sentAt = performance.now();
  }

  /** Ends the gesture, its last state as one undoable edit. */
  private finish(): void {
    const gesture = this.gesture;
    if (!gesture) return;
    if (this.frame) cancelAnimationFrame(this.frame);
    this.frame = 0;
    this.apply(gesture, true);
    this.end();
  }

  private end(): void {
    this.gesture = null;
    delete this.status.dataset.drag;
  }
}

/** The point `depth` ahead of the eye on its line of sight. */
function pointAhead(camera: Camera, depth: number): Vec3 {
  // depthOf is linear along the line of sight, so the point at depth d is the eye plus d × forward.
  const ahead = dolly(camera, 1, 1 - depth).position;
  return ahead;
}

/** The centre (`coords`) of the ungrouped item whose block holds the cursor, or null. */
function pickedCentre(ast: SceneAst, cursor: number): Vec3 | null {
  const block = blockAt(ast, cursor);
  if (!block || block.name !== 'item' || lastEntry(block, 'group_id')) return null;
  const coords = lastEntry(block, 'coords');
  if (!coords) return [0, 0, 0];
  return coords.valid && coords.numbers.length === 3 ? [coords.numbers[0], coords.numbers[1], coords.numbers[2]] : null;
}
