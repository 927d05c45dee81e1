/**
 * The text a **New** scene starts from: a few lines that render something pleasant at once, with
 * comments saying what to try. It is a scene of the user's own from the first keystroke.
 */

/** The template of a new scene. */
export const NEW_SCENE_TEMPLATE = `# A new scene of your own: it is kept in this browser (My scenes).
# Try: change a colour (RRGGBB), move the ball (coords x y z: z is up),
# or copy the item block to add another. Reference lists every key.

global {
  width       480
  height      360
  distscreen  900      # the lens: larger zooms in
  max_reflect 3
}

eye {
  coords  -600 0 150
  rot     0 13 0       # look down a little
}

light {                # a warm light, front left
  coords  -300 300 400
  color   FFE2B8
}

light {                # a dim cool fill from the right: no light at all shows colours flat
  coords  -200 -400 200
  color   6080B0
}

item {
  type    sphere
  radius  60
  color   3A86FF       # try FF6B35
  reflect 25           # a 25% mirror: try 0 or 80
}

item {
  type          plane
  coords        0 0 -60
  checkerboard  60
  color         F2F2F2
  color2        30343F
}
`;
