/**
 * The shapes of the language's value words, as patterns for the page's highlighting and value
 * handles: what the parser reads as a decimal number (`read-number.ts` reads it by hand, digit by
 * digit, to make no string) and as a colour. Defined here, once, beside the parser that owns them.
 */

/** Six hexadecimal digits, a colour's `RRGGBB`. */
const COLOUR_DIGITS = '[0-9A-Fa-f]{6}';

/** A whole word that is a decimal number: `[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?`. */
export const DECIMAL_WORD = /^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$/;

/** A whole word that is a colour, `RRGGBB`. */
export const COLOUR_WORD = new RegExp(`^${COLOUR_DIGITS}$`);

/** Six hexadecimal digits anywhere: a quick test that a line may hold a colour word. */
export const COLOUR_DIGITS_IN_TEXT = new RegExp(COLOUR_DIGITS);

/** A colour written after `#` (which starts a comment), its digits captured. */
export const HASH_COLOUR = new RegExp(`^#(${COLOUR_DIGITS})\\b`);
