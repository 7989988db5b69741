#!/usr/bin/python3
"""PyTorch's time for one upscale, the reference beside `headforge maps upscale` (issue 13; docs/performance.md).

  BENCH_THREADS=2 /usr/bin/python3 bench/superres_torch.py --net rrdbnet --size 256 [--tile 128] [--pad 10]
                                                            [--max-tiles N] [--weights FILE.pth]

The networks are BasicSR's RRDBNet (x4, paper size: 23 blocks, nf 64, gc 32) and Real-ESRGAN's SRVGGNetCompact
(realesr-general-x4v3's size: nf 64, 32 convs), as scripts/make_superres_fixtures.py writes them out; random weights
(seeded; --save-weights FILE.pth writes them for scripts/convert_weights.py, so headforge runs the same network)
unless --weights gives a state dict.
The image is size x size x 3 random values; tiling is Real-ESRGAN's tile_process (RealESRGANer: tile, tile_pad,
the padded tile through the network, its own part kept), eval mode, no grad, float32, torch.set_num_threads
(BENCH_THREADS, default 2). --max-tiles N runs only the first N tiles and also reports the extrapolation to all of
them (labelled as such). Prints one JSON line: wall seconds (total and per tile), peak RSS (VmHWM) and its value
after import, FLOPs counted from the conv shapes, threads.
"""

import argparse
import json
import math
import os
import resource
import sys
import time

import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from make_superres_fixtures import RRDBNet, SRVGGNetCompact  # noqa: E402

torch.set_num_threads(int(os.environ.get("BENCH_THREADS", "2")))


def vm_hwm_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def conv_flops(net, x):
    """2 * Cin * Cout * k * k * Hout * Wout summed over the convs of one forward of x."""
    total = [0]

    def hook(m, inp, out):
        total[0] += 2 * m.in_channels // m.groups * m.out_channels * m.kernel_size[0] * m.kernel_size[1] * \
            out.shape[0] * out.shape[2] * out.shape[3]
    hs = [m.register_forward_hook(hook) for m in net.modules() if isinstance(m, torch.nn.Conv2d)]
    with torch.no_grad():
        net(x)
    for h in hs:
        h.remove()
    return total[0]


def tile_process(net, img, scale, tile, pad, max_tiles):
    _, c, h, w = img.shape
    out = img.new_zeros((1, c, h * scale, w * scale))
    tiles_x, tiles_y = math.ceil(w / tile), math.ceil(h / tile)
    done = 0
    for y in range(tiles_y):
        for x in range(tiles_x):
            if max_tiles and done >= max_tiles:
                return out, done, tiles_x * tiles_y
            x0, y0 = x * tile, y * tile
            x1, y1 = min(x0 + tile, w), min(y0 + tile, h)
            px0, py0, px1, py1 = max(x0 - pad, 0), max(y0 - pad, 0), min(x1 + pad, w), min(y1 + pad, h)
            o = net(img[:, :, py0:py1, px0:px1])
            oy, ox = (y0 - py0) * scale, (x0 - px0) * scale
            out[:, :, y0 * scale:y1 * scale, x0 * scale:x1 * scale] = \
                o[:, :, oy:oy + (y1 - y0) * scale, ox:ox + (x1 - x0) * scale]
            done += 1
    return out, done, tiles_x * tiles_y


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--net", choices=["rrdbnet", "srvgg"], required=True)
    p.add_argument("--size", type=int, required=True)
    p.add_argument("--tile", type=int, default=128)
    p.add_argument("--pad", type=int, default=10)
    p.add_argument("--max-tiles", type=int, default=0)
    p.add_argument("--weights", default="")
    p.add_argument("--save-weights", default="", help="write the (random) state dict here and exit")
    a = p.parse_args()
    rss_import = vm_hwm_mib()
    torch.manual_seed(13)
    net = RRDBNet(3, 3, 4, 64, 23, 32) if a.net == "rrdbnet" else SRVGGNetCompact(3, 3, 64, 32, 4, "prelu")
    if a.weights:
        net.load_state_dict(torch.load(a.weights, map_location="cpu"))
    net.eval()
    if a.save_weights:
        torch.save(net.state_dict(), a.save_weights)
        return
    img = torch.rand(1, 3, a.size, a.size, generator=torch.Generator().manual_seed(1))
    tile = a.tile if a.tile > 0 else a.size
    flops_tile = conv_flops(net, img[:, :, :min(tile + 2 * a.pad, a.size), :min(tile + 2 * a.pad, a.size)])
    with torch.no_grad():
        t0 = time.perf_counter()
        _, done, total = tile_process(net, img, 4, tile, a.pad, a.max_tiles)
        wall = time.perf_counter() - t0
    r = {"net": a.net, "in": a.size, "out": a.size * 4, "tile": tile, "pad": a.pad, "tiles_run": done,
         "tiles_total": total, "wall_s": wall, "s_per_tile": wall / done,
         "rss_peak_mib": vm_hwm_mib(), "rss_after_import_mib": rss_import,
         "flops_first_padded_tile": flops_tile, "threads": torch.get_num_threads(), "torch": torch.__version__}
    if done < total:
        r["extrapolated_wall_s_all_tiles"] = wall / done * total
    print(json.dumps(r))


if __name__ == "__main__":
    main()
