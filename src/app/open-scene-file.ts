/**
 * A scene file the user hands to the page (Open, or dropped on the editor): read as UTF-8 text
 * within the size limit, and refused with a message when it is not a scene (an image dropped by
 * mistake, a file of another encoding).
 */

import { MAX_SCENE_LENGTH } from '../scene-lang/index.ts';
import { notSceneText } from './scene-library.ts';

export async function readSceneFile(file: File): Promise<{ text: string } | { error: string }> {
  const name = JSON.stringify(file.name.length > 80 ? `${file.name.slice(0, 80)}…` : file.name);
  if (file.size > MAX_SCENE_LENGTH) return { error: `${name} is ${file.size} bytes, more than the limit of ${MAX_SCENE_LENGTH} for a scene` };
  let text: string;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(await file.arrayBuffer());
  } catch {
    return { error: `${name} is not UTF-8 text, so it is not a scene` };
  }
  if (text.charCodeAt(0) === 0xfeff) text = text.slice(1); // a byte-order mark is not part of the scene
  const notScene = notSceneText(text);
  return notScene ? { error: `${name} cannot be opened: ${notScene}` } : { text };
}
