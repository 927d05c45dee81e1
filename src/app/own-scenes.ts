/**
 * The user's own scenes ("My scenes"): made by **New**, by duplicating a scene, by opening a file
 * or a shared link. Each is kept in IndexedDB (`SceneStore`) and opened as `#my=ID`. Edits reach
 * it through the drafts: `DraftSaver` writes them to localStorage at once (synchronously, so a
 * reload or a closed tab loses nothing), then `kept` copies the text into IndexedDB and, once it
 * is there, drops the draft. A draft found when a scene opens is newer than its record and wins.
 * Where IndexedDB refuses, the scenes live in memory for the session and the page says so once.
 */

import { removeDraft, type GalleryScene } from './scene-library.ts';
import { SceneStore, type StoredScene } from './scene-store.ts';

/** The fragment prefix of an own scene's link (`#my=ID`). */
export const OWN_SCENE_PREFIX = 'my=';
/** The prefix of an own scene's key (its draft is `rt-studio.draft.my:ID`). */
const OWN_KEY_PREFIX = 'my:';
/** The longest name a scene may be given. */
export const MAX_SCENE_NAME_LENGTH = 80;

/** An own scene as the page shows it: a `GalleryScene` whose name can change. */
export class OwnScene implements GalleryScene {
  /** The text it was opened with in this session: what the drafts compare its edits with. */
  readonly original: string;
  constructor(public record: StoredScene) {
    this.original = record.text;
  }
  get id(): string {
    return this.record.id;
  }
  get name(): string {
    return this.record.name;
  }
  get key(): string {
    return OWN_KEY_PREFIX + this.record.id;
  }
  get fragment(): string {
    return `#${OWN_SCENE_PREFIX}${this.record.id}`;
  }
  /** Its textures resolve on this site, as a gallery scene's do. */
  get path(): string {
    return 'scenes/mine.rt';
  }
}

/** A name as the user may give it: trimmed, without `.rt`, within the length limit; null for none. */
export function cleanName(name: string): string | null {
  const cleaned = name.trim().replace(/\.rt$/i, '').trim().slice(0, MAX_SCENE_NAME_LENGTH);
  return cleaned || null;
}

/** A new scene id: time and randomness, short enough for a link. */
function newId(): string {
  const random = crypto.getRandomValues(new Uint32Array(1))[0].toString(36);
  return `${Date.now().toString(36)}${random}`;
}

export interface OwnScenesHost {
  /** The store refused (`reason`); `first` is true the first time (the page says so once). */
  storageFailed(reason: string): void;
  /** The list changed (a scene added, renamed, removed or written). */
  changed(): void;
}

export class OwnScenes {
  private readonly scenes = new Map<string, OwnScene>();
  private loaded: Promise<void> | null = null;
  /** Scenes whose newest text is in no storage (IndexedDB refused it): the page asks before closing. */
  readonly unsaved = new Set<string>();

  constructor(
    private readonly host: OwnScenesHost,
    private readonly store = new SceneStore(),
  ) {}

  /** Reads the stored scenes, once; resolves even when the store fails (the list is then empty). */
  load(): Promise<void> {
    this.loaded ??= this.store.list().then((listed) => {
      if ('reason' in listed) {
        this.host.storageFailed(listed.reason);
        return;
      }
      for (const record of listed.scenes) if (!this.scenes.has(record.id)) this.scenes.set(record.id, new OwnScene(record));
      this.host.changed();
    });
    return this.loaded;
  }

  /** Every own scene, oldest first. */
  get all(): OwnScene[] {
    return [...this.scenes.values()].sort((a, b) => a.record.created - b.record.created);
  }

  find(id: string): OwnScene | undefined {
    return this.scenes.get(id);
  }

  /** The scene that arrived in the link whose text hashes to `hash`, if it was opened here before. */
  findShared(hash: string): OwnScene | undefined {
    return this.all.find((scene) => scene.record.sharedHash === hash);
  }

  /** `base`, or `base 2`, `base 3`, … : a name no own scene has. */
  uniqueName(base: string, except?: OwnScene): string {
    const taken = new Set(this.all.filter((scene) => scene !== except).map((scene) => scene.name));
    if (!taken.has(base)) return base;
    for (let n = 2; ; n++) if (!taken.has(`${base} ${n}`)) return `${base} ${n}`;
  }

  /** Makes a new own scene (named uniquely after `name`) and stores it. */
  add(name: string, text: string, origin: string, sharedHash?: string): OwnScene {
    const now = Date.now();
    const record: StoredScene = { id: newId(), name: this.uniqueName(cleanName(name) ?? 'scene'), text, origin, created: now, modified: now, ...(sharedHash ? { sharedHash } : {}) };
    const scene = new OwnScene(record);
    this.scenes.set(record.id, scene);
    void this.write(scene);
    this.host.changed();
    return scene;
  }

  /** Renames a scene (to a unique name); returns the name it got, or null for an empty name. */
  rename(scene: OwnScene, name: string): string | null {
    const cleaned = cleanName(name);
    if (cleaned === null) return null;
    scene.record = { ...scene.record, name: this.uniqueName(cleaned, scene), modified: Date.now() };
    void this.write(scene);
    this.host.changed();
    return scene.name;
  }

  /** Forgets a scene; returns its record, which `restore` puts back (Undo). */
  remove(scene: OwnScene): StoredScene {
    this.scenes.delete(scene.id);
    this.unsaved.delete(scene.id);
    removeDraft(scene);
    void this.store.remove(scene.id).then((outcome) => outcome.ok || this.host.storageFailed(outcome.reason));
    this.host.changed();
    return scene.record;
  }

  /** Puts back a removed scene (as a new object: the removed one is done with). */
  restore(record: StoredScene): OwnScene {
    const scene = new OwnScene(record);
    this.scenes.set(record.id, scene);
    void this.write(scene);
    this.host.changed();
    return scene;
  }

  /** The drafts kept `text` for `scene`: copy it into the store, and drop the draft once it is there. */
  kept(scene: OwnScene, text: string): void {
    if (!this.scenes.has(scene.id)) return; // removed meanwhile
    if (text === scene.record.text) return;
    scene.record = { ...scene.record, text, modified: Date.now() };
    void this.write(scene);
  }

  /**
   * The record of `scene` as stored now, when another tab wrote it since this tab's copy (a later
   * `modified`); else null. Another tab's write drops its draft, so a draft's removal says only "look".
   */
  async storedSince(scene: OwnScene): Promise<StoredScene | null> {
    const stored = await this.store.get(scene.id);
    return stored !== null && stored.modified > scene.record.modified ? stored : null;
  }

  private async write(scene: OwnScene): Promise<void> {
    const record = scene.record;
    const outcome = await this.store.put(record);
    if (!outcome.ok) {
      this.unsaved.add(scene.id);
      this.host.storageFailed(outcome.reason);
      return;
    }
    this.unsaved.delete(scene.id);
    // The draft holds nothing newer than this record: drop it (a later edit writes a new one).
    if (scene.record === record && this.scenes.has(scene.id)) removeDraft(scene);
    this.host.changed();
  }
}

/** Whether `scene` is one of the user's own. */
export const isOwnScene = (scene: GalleryScene): scene is OwnScene => scene instanceof OwnScene;
