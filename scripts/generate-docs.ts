/** `npm run docs`: writes docs/scene-language.md from the key table. */

import { writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { languageReference } from '../src/scene-lang/reference.ts';

const target = resolve(import.meta.dirname, '../docs/scene-language.md');
writeFileSync(target, languageReference());
console.log(`wrote ${target}`);
