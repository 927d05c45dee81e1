/**
 * A path traced scene for the host's tests, small and quick: the gallery's Cornell box
 * (`scenes/cornell-box.rt`: red and green walls, an emitting ceiling panel, a diffuse and a
 * mirror ball) at `size × size` pixels, its framing kept (distscreen scales with the size), with
 * `spp` samples per pixel. Its panel is the only light, so every pixel is noisy at a few samples.
 */
export function smallCornellBox(size: number, spp: number, bounces = 4): string {
  const wall = (comment: string, coords: string, rot: string, colour: string) =>
    `item # ${comment}\n{\n type plane\n coords ${coords}\n rot ${rot}\n color ${colour}\n limits -280 280 -280 280 0 0\n}\n`;
  return (
    `global\n{\n width ${size}\n height ${size}\n distscreen ${Math.round((358 * size) / 256)}\n integrator path\n spp ${spp}\n bounces ${bounces}\n}\n` +
    'eye\n{\n coords -780 0 280\n}\n' +
    wall('floor', '280 0 0', '0 0 0', 'D2D2D2') +
    wall('ceiling', '280 0 560', '180 0 0', 'D2D2D2') +
    wall('back wall', '560 0 280', '0 -90 0', 'D2D2D2') +
    wall('left wall, red', '280 280 280', '90 0 0', 'A8201C') +
    wall('right wall, green', '280 -280 280', '-90 0 0', '2E8A2A') +
    'item # the panel\n{\n type plane\n coords 300 0 559\n rot 180 0 0\n color D2D2D2\n emit FFE6C4\n emit_power 14\n limits -65 65 -80 80 0 0\n}\n' +
    'item # diffuse ball\n{\n type sphere\n coords 370 110 100\n radius 100\n color E0E0E0\n}\n' +
    'item # mirror ball\n{\n type sphere\n coords 200 -120 100\n radius 100\n reflect 100\n}\n'
  );
}
