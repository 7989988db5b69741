#!/usr/bin/python3
"""Fixtures of the VGG19 perceptual term (issue 13; spec §7.2; models/vgg19), made once with Debian's python3-torch
and python3-torchvision; the tests never import torch.

    /usr/bin/python3 scripts/make_vgg19_fixtures.py

The network is torchvision's own VGG19 `features` (torchvision.models.vgg.make_layers of configuration E) at
block-1 width 4 instead of 64 (the same layout and names, a 256th of the weights), random weights. Written to
tests/fixtures/vgg19/:
  converted.h5     its state dict saved as torchvision's file is (features.*, plus a classifier.* tensor the
                   converter must drop), through scripts/convert_weights.py --kind vgg19;
  features.hfx     x [1, 3, 32, 32]; out:<i> the outputs before ReLU of conv1_2, conv2_2, conv3_4, conv4_4, conv5_4
                   (BasicSR's VGGFeatureExtractor), float64; g:<i> upstream gradients and grad:x the gradient of
                   sum_i <out_i, g_i> in x;
  perceptual.hfx   BasicSR's PerceptualLoss (use_input_norm, layer weights 0.1, 0.1, 1, 1, 1, L1, perceptual weight
                   1, no style term) of output x against gt ([2, 3, 32, 32] in [0, 1]): loss, grad:x; and of a
                   1-channel pair x1, gt1 given to VGG as grey RGB: loss1, grad:x1.
"""

import os
import sys
import tempfile

import torch
import torch.nn as nn
import torch.nn.functional as F
from torchvision.models.vgg import cfgs, make_layers

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import convert_weights  # noqa: E402
import make_torch_fixtures as base  # noqa: E402

base.OUT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "vgg19")
WIDTH = 4
LAYERS = {"conv1_2": 2, "conv2_2": 7, "conv3_4": 16, "conv4_4": 25, "conv5_4": 34}  # torchvision's features index
LAYER_WEIGHTS = {"conv1_2": 0.1, "conv2_2": 0.1, "conv3_4": 1.0, "conv4_4": 1.0, "conv5_4": 1.0}
MEAN = torch.tensor([0.485, 0.456, 0.406]).view(1, 3, 1, 1)
STD = torch.tensor([0.229, 0.224, 0.225]).view(1, 3, 1, 1)


class Vgg19(nn.Module):
    """torchvision's vgg19 `features` at another width; forward gives BasicSR's features before ReLU."""

    def __init__(self, width):
        super().__init__()
        cfg = [v if v == "M" else v * width // 64 for v in cfgs["E"]]
        self.features = make_layers(cfg, batch_norm=False)

    def forward(self, x):
        out = {}
        for i, layer in enumerate(self.features):
            x = layer(x)
            if i in LAYERS.values():
                out[i] = x.clone()  # torchvision's ReLUs are in place (BasicSR clones too)
            if i == max(LAYERS.values()):
                break
        return [out[i] for i in LAYERS.values()]


def perceptual_loss(net, x, gt):
    """BasicSR's PerceptualLoss.forward with Real-ESRGAN's options (the percep part)."""
    if x.shape[1] == 1:
        x, gt = x.repeat(1, 3, 1, 1), gt.repeat(1, 3, 1, 1)
    norm = lambda t: (t - MEAN.to(t.dtype)) / STD.to(t.dtype)  # noqa: E731
    fx, fg = net(norm(x)), net(norm(gt.detach()))
    return sum(F.l1_loss(a, b) * w for a, b, w in zip(fx, fg, LAYER_WEIGHTS.values()))


def main():
    os.makedirs(base.OUT_DIR, exist_ok=True)
    torch.manual_seed(1901)
    net = Vgg19(WIDTH)
    with torch.no_grad():  # torchvision's init leaves zero biases: random ones test them too
        for m in net.modules():
            if isinstance(m, nn.Conv2d):
                m.bias.uniform_(-0.1, 0.1)
    sd = dict(net.state_dict())
    sd["classifier.0.weight"] = torch.randn(8, 4)  # torchvision's file has the classifier: dropped
    with tempfile.TemporaryDirectory() as d:
        pth = os.path.join(d, "vgg19-width4.pth")
        torch.save(sd, pth)
        assert convert_weights.main(["--kind", "vgg19", pth, os.path.join(base.OUT_DIR, "converted.h5")]) == 0
    net = net.double().eval()
    for p in net.parameters():
        p.requires_grad_(False)

    c = base.Case(1902)
    x = c.randn(1, 3, 32, 32).double().requires_grad_(True)
    outs = net(x)
    gs = [c.randn(*o.shape) for o in outs]
    (gx,) = torch.autograd.grad(sum((o * g.double()).sum() for o, g in zip(outs, gs)), [x])
    data = {"x": x.detach(), "grad:x": gx, "num_outputs": base.ints(len(outs))}
    for i, (o, g) in enumerate(zip(outs, gs)):
        data[f"out:{i}"] = o.detach()
        data[f"g:{i}"] = g
    base.write_fixture("features", data)

    c = base.Case(1903)
    data = {}
    for suffix, ch, n in (("", 3, 2), ("1", 1, 1)):
        x = c.rand(n, ch, 32, 32).double().requires_grad_(True)
        gt = c.rand(n, ch, 32, 32).double()
        loss = perceptual_loss(net, x, gt)
        (gx,) = torch.autograd.grad(loss, [x])
        data.update({"x" + suffix: x.detach(), "gt" + suffix: gt, "loss" + suffix: loss.detach().reshape(1),
                     "grad:x" + suffix: gx})
    base.write_fixture("perceptual", data)


if __name__ == "__main__":
    main()
