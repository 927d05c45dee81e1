/**
 * The user's own scenes ("My scenes"), kept in the browser's IndexedDB: a small layer of our own
 * over the IndexedDB API, one object store of records by id. Every call resolves; none throws.
 * Where IndexedDB is missing, blocked (a private window, a policy), broken or full, a call
 * resolves to a failure with a reason for the user, and the page keeps the scenes in memory for
 * the session (see `OwnScenes`), as the drafts do when localStorage refuses them.
 */

/** One scene of the user's, as stored. */
export interface StoredScene {
  /** Its id: stable for the scene's life, part of its link (`#my=ID`). */
  readonly id: string;
  /** The name it is shown by (without `.rt`); the user may rename it. */
  readonly name: string;
  readonly text: string;
  /** Where it came from: `new`, `file`, `shared`, `copy:NAME` (a gallery scene duplicated) or `copy` (one of these). */
  readonly origin: string;
  /** For a scene that arrived in a link: a hash of the link's text, so opening the link again opens this scene. */
  readonly sharedHash?: string;
  /** When it was made and last written (ms since 1970). */
  readonly created: number;
  readonly modified: number;
}

/** What a write did: done, or refused with a reason for the user. */
export type StoreOutcome = { readonly ok: true } | { readonly ok: false; readonly reason: string };

const DATABASE = 'rt-studio';
const STORE = 'scenes';
const VERSION = 1;

/** A reason for the user, from what IndexedDB threw or reported. */
function reasonOf(error: unknown): string {
  const name = error instanceof DOMException ? error.name : '';
  if (name === 'QuotaExceededError') return 'the browser’s storage for this site is full';
  if (name === 'SecurityError' || name === 'InvalidStateError') return 'this browser does not let the page keep data (a private window or a policy)';
  const message = error instanceof Error ? error.message : String(error);
  return message ? `the browser’s database failed (${message})` : 'the browser’s database failed';
}

/** The request's result as a promise. */
function settled<T>(request: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    request.onsuccess = () => resolve(request.result);
    request.onerror = () => reject(request.error);
  });
}

export class SceneStore {
  private database: Promise<IDBDatabase> | null = null;

  /** Opens the database once; a failure is kept, so later calls fail at once with the same reason. */
  private open(): Promise<IDBDatabase> {
    this.database ??= new Promise<IDBDatabase>((resolve, reject) => {
      if (typeof indexedDB === 'undefined' || indexedDB === null) {
        reject(new Error('this browser has no IndexedDB'));
        return;
      }
      let request: IDBOpenDBRequest;
      try {
        request = indexedDB.open(DATABASE, VERSION);
      } catch (error) {
        reject(error);
        return;
      }
      request.onupgradeneeded = () => {
        if (!request.result.objectStoreNames.contains(STORE)) request.result.createObjectStore(STORE, { keyPath: 'id' });
      };
      request.onsuccess = () => resolve(request.result);
      request.onerror = () => reject(request.error);
      request.onblocked = () => reject(new Error('another tab holds an older version of the database open'));
    });
    return this.database;
  }

  /** Runs `work` in a transaction and resolves when it has committed. */
  private async run<T>(mode: IDBTransactionMode, work: (store: IDBObjectStore) => IDBRequest<T>): Promise<T> {
    const database = await this.open();
    const transaction = database.transaction(STORE, mode);
    const result = settled(work(transaction.objectStore(STORE)));
    await new Promise<void>((resolve, reject) => {
      transaction.oncomplete = () => resolve();
      transaction.onerror = () => reject(transaction.error);
      transaction.onabort = () => reject(transaction.error ?? new Error('the write was aborted'));
    });
    return result;
  }

  /** Every stored scene, oldest first; or why there are none to read. */
  async list(): Promise<{ scenes: StoredScene[] } | { reason: string }> {
    try {
      const scenes = await this.run('readonly', (store) => store.getAll() as IDBRequest<StoredScene[]>);
      return { scenes: scenes.sort((a, b) => a.created - b.created) };
    } catch (error) {
      return { reason: reasonOf(error) };
    }
  }

  /** The stored scene of `id`, or null when there is none or the store cannot be read. */
  async get(id: string): Promise<StoredScene | null> {
    try {
      return ((await this.run('readonly', (store) => store.get(id) as IDBRequest<StoredScene | undefined>)) ?? null);
    } catch {
      return null;
    }
  }

  /** Writes a scene (a new one, or over the one of the same id). */
  async put(scene: StoredScene): Promise<StoreOutcome> {
    try {
      await this.run('readwrite', (store) => store.put(scene));
      return { ok: true };
    } catch (error) {
      return { ok: false, reason: reasonOf(error) };
    }
  }

  /** Forgets a scene. */
  async remove(id: string): Promise<StoreOutcome> {
    try {
      await this.run('readwrite', (store) => store.delete(id));
      return { ok: true };
    } catch (error) {
      return { ok: false, reason: reasonOf(error) };
    }
  }
}
