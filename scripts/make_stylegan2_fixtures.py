#!/usr/bin/python3
"""PyTorch parity fixtures for the StyleGAN2 blocks of the texture generator (tests/models/stylegan2_parity_test.cpp).

Run with Debian's interpreter (python3-torch):  /usr/bin/python3 scripts/make_stylegan2_fixtures.py
It rewrites tests/fixtures/stylegan2/*.hfx deterministically, in the format of scripts/make_torch_fixtures.py (whose
writer and FIR reference it reuses). The references follow NVlabs/stylegan2-ada-pytorch (training/networks.py,
torch_utils/ops/conv2d_resample.py), written out with torch's own ops, inputs float32, results float64:
  - sg2_synthesis_layer_up: SynthesisLayer with up = 2, non-fused modulated conv, demodulation from the full
    [N, O, I, k, k] modulated weight, constant noise x strength, bias, lrelu x sqrt(2);
  - sg2_torgb: ToRGBLayer (1x1 modulated conv without demodulation, styles / sqrt(I), bias);
  - sg2_discriminator_block: a resnet DiscriminatorBlock (conv0 3x3, conv1 3x3 with FIR + stride 2, skip 1x1 with
    FIR down-sampling and no bias, both x sqrt(1/2)), equalised-lr weight gains.
"""

import math
import os
import sys

import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_torch_fixtures as base  # noqa: E402

base.OUT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "stylegan2")
SQRT2 = math.sqrt(2.0)


def lrelu(x, gain=1.0):
    return F.leaky_relu(x, 0.2) * SQRT2 * gain


def up_conv(x, w, f):
    """conv2d_resample(up=2, padding=1) for a 3x3 w [O, I, 3, 3]: transposed conv (stride 2) then FIR gain 4."""
    y = F.conv_transpose2d(x, w.transpose(0, 1), stride=2)
    return base.upfirdn2d_ref(y, f, padding=(1, 1, 1, 1), gain=4)


def down_conv(x, w, f):
    """conv2d_resample(down=2): 3x3 pads the FIR by 2 then a stride-2 conv; 1x1 FIR-downsamples then convolves."""
    if w.shape[-1] == 1:
        return F.conv2d(base.upfirdn2d_ref(x, f, down=(2, 2), padding=(1, 1, 1, 1)), w)
    return F.conv2d(base.upfirdn2d_ref(x, f, padding=(2, 2, 2, 2)), w, stride=2)


def synthesis_layer_case(name, seed):
    c = base.Case(seed)
    n, i, o, r = 2, 3, 4, 8
    diff = {"x": c.randn(n, i, r // 2, r // 2), "w": c.randn(o, i, 3, 3), "s": c.rand(n, i, lo=0.5, hi=1.5),
            "b": c.randn(o, scale=0.1), "strength": c.randn(1, scale=0.3)}
    noise = c.randn(r, r)
    f = base.setup_filter_1331()

    def layer(x, w, s, b, strength):
        wm = w[None] * s[:, None, :, None, None]
        d = (wm.square().sum(dim=[2, 3, 4]) + 1e-8).rsqrt()
        y = up_conv(x * s[:, :, None, None], w, f) * d[:, :, None, None]
        y = y + noise.double()[None, None] * strength
        return lrelu(y + b[None, :, None, None])

    y, leaves = base.run(layer, diff)
    base.write_fixture(name, {**diff, "noise": noise, **base.finish(c, y, leaves, list(diff))})


def torgb_case(name, seed):
    c = base.Case(seed)
    n, i, o, r = 2, 5, 4, 4
    diff = {"x": c.randn(n, i, r, r), "w": c.randn(o, i, 1, 1), "s": c.randn(n, i), "b": c.randn(o, scale=0.1)}

    def layer(x, w, s, b):
        s = s / math.sqrt(i)
        return F.conv2d(x * s[:, :, None, None], w) + b[None, :, None, None]

    y, leaves = base.run(layer, diff)
    base.write_fixture(name, {**diff, **base.finish(c, y, leaves, list(diff))})


def discriminator_block_case(name, seed):
    c = base.Case(seed)
    n, t, o, r = 2, 3, 4, 8
    diff = {"x": c.randn(n, t, r, r), "w0": c.randn(t, t, 3, 3), "b0": c.randn(t, scale=0.1),
            "w1": c.randn(o, t, 3, 3), "b1": c.randn(o, scale=0.1), "wskip": c.randn(o, t, 1, 1)}
    f = base.setup_filter_1331()

    def block(x, w0, b0, w1, b1, wskip):
        g = math.sqrt(0.5)
        y = down_conv(x, wskip / math.sqrt(t), f) * g
        h = lrelu(F.conv2d(x, w0 / math.sqrt(t * 9), padding=1) + b0[None, :, None, None])
        h = lrelu(down_conv(h, w1 / math.sqrt(t * 9), f) + b1[None, :, None, None], g)
        return y + h

    y, leaves = base.run(block, diff)
    base.write_fixture(name, {**diff, **base.finish(c, y, leaves, list(diff))})


def main():
    os.makedirs(base.OUT_DIR, exist_ok=True)
    for old in os.listdir(base.OUT_DIR):
        if old.endswith(".hfx"):
            os.remove(os.path.join(base.OUT_DIR, old))
    torch.set_num_threads(1)
    synthesis_layer_case("sg2_synthesis_layer_up", 1101)
    torgb_case("sg2_torgb", 1102)
    discriminator_block_case("sg2_discriminator_block", 1103)


if __name__ == "__main__":
    main()
