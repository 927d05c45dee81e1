/**
 * The pick map as the language worker sends it (`PickMapSender`) and the page reads it
 * (`PickMapReceiver`): per-item columns equal to those sent last are left out and kept by the
 * page, whatever renders came between; the blocks' offsets always come.
 */

import { describe, expect, it } from 'vitest';
import { PickMapReceiver, PickMapSender, parse, pickMapOf, type PickMap } from '../../src/scene-lang/index.ts';
import { buildClean } from '../support/scenes.ts';

const HEAD = 'global {\n width 40\n height 30\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 40 40\n}\n';
const sphere = (radius: string) => `item {\n type sphere\n radius ${radius}\n}\n`;

const mapOf = (text: string): PickMap => pickMapOf(buildClean(text).scene, parse(text).ast);
/** A pick map's numbers, as plain arrays (a transferred one's own arrays may be reused). */
const numbers = (map: PickMap) => Object.fromEntries(Object.entries(map).map(([key, array]) => [key, Array.from(array as ArrayLike<number>)]));

describe('pick map updates', () => {
  it('leave out the per-item columns that are the same as the last sent, and the page keeps them', () => {
    const sender = new PickMapSender();
    const receiver = new PickMapReceiver();
    const texts = [HEAD + sphere('20') + sphere('5'), HEAD + sphere('201') + sphere('5'), HEAD + '# a comment\n' + sphere('201') + sphere('5'), HEAD + sphere('201') + 'item {\n type plane\n}\n'];
    const sent = texts.map((text) => sender.update(mapOf(text)));
    expect(sent.map(({ update }) => update.itemBlock === null)).toEqual([false, true, true, false]);
    // What is left out is not transferred: the worker keeps no array it handed over.
    expect(sent.map(({ transfer }) => transfer.length)).toEqual([5, 2, 2, 5]);
    for (const [i, { update }] of sent.entries()) expect(numbers(receiver.receive(update))).toEqual(numbers(mapOf(texts[i])));
  });

  it('refuses an update that keeps columns the page never received', () => {
    const sender = new PickMapSender();
    sender.update(mapOf(HEAD + sphere('20')));
    const { update } = sender.update(mapOf(HEAD + sphere('21')));
    expect(() => new PickMapReceiver().receive(update)).toThrow(/never received/);
  });
});
