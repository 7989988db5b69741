#!/usr/bin/python3
"""torchvision's VGG19 weights -> a headforge checkpoint (the vgg19 kind of scripts/convert_weights.py), for the
perceptual term of stage superres (spec §7.2; models/vgg19/vgg19.h).

    /usr/bin/python3 scripts/convert_weights.py --kind vgg19 vgg19-dcbb9e9d.pth OUT.h5

Reads torchvision's vgg19 state dict (vgg19-dcbb9e9d.pth, or any state dict with its names): the 16 convs
features.<i>.weight / .bias of configuration E up to conv5_4 (features.34), their shapes checked against the layout
(block 1's width from features.0.weight: 64 in torchvision's file; the fixtures use narrower ones); the classifier
(classifier.*) is dropped, since the perceptual loss stops at conv5_4. A batch-norm VGG19 (vgg19_bn) or any other
layout is refused, naming the tensor at fault. The output has model type vgg19, the names unchanged, float32; it is
written to a temporary name in the target folder and renamed into place.
"""

import os
import re
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from convert_fid_inception import as_numpy, write_checkpoint  # noqa: E402
from convert_real_esrgan import ConversionError  # noqa: E402

BLOCK_CONVS = [2, 2, 4, 4, 4]  # configuration E
BLOCK_WIDTH = [1, 2, 4, 8, 8]


def conv_layers(width):
    """(features index, BasicSR name, weight shape) of the 16 convs for block-1 width `width`."""
    out, index, cin = [], 0, 3
    for b, (n, m) in enumerate(zip(BLOCK_CONVS, BLOCK_WIDTH)):
        for k in range(n):
            out.append((index, f"conv{b + 1}_{k + 1}", (width * m, cin, 3, 3)))
            cin = width * m
            index += 2
        index += 1  # the max pool
    return out


def convert_vgg19(in_path, out_path):
    try:
        sd = torch.load(in_path, map_location="cpu")
    except Exception as e:  # noqa: BLE001 - any unreadable file is the same user error
        raise ConversionError(f"{in_path}: cannot read it as a PyTorch file ({e})")
    if not isinstance(sd, dict) or not all(isinstance(v, torch.Tensor) for v in sd.values()):
        raise ConversionError(f"{in_path}: not a state dict")
    w0 = sd.get("features.0.weight")
    if w0 is None or w0.dim() != 4:
        raise ConversionError(f"{in_path}: no 4-d features.0.weight: not torchvision's VGG19")
    width = w0.shape[0]
    layers = conv_layers(width)
    expected = {}
    for index, _, shape in layers:
        expected[f"features.{index}.weight"] = shape
        expected[f"features.{index}.bias"] = (shape[0],)
    if any(re.search(r"\.running_mean$", n) for n in sd):
        raise ConversionError(f"{in_path}: a batch-norm VGG (vgg19_bn); the perceptual loss uses torchvision's plain "
                              f"vgg19 (vgg19-dcbb9e9d.pth)")
    for name, t in sd.items():
        if name.startswith("classifier."):
            continue
        if name not in expected:
            raise ConversionError(f"{in_path}: unexpected tensor {name} {tuple(t.shape)}; expected torchvision's "
                                  f"vgg19 (features.0 ... features.34, classifier.*)")
        if tuple(t.shape) != expected[name]:
            raise ConversionError(f"{in_path}: {name} is {tuple(t.shape)}, expected {expected[name]} for VGG19 with "
                                  f"block-1 width {width}")
    missing = [n for n in expected if n not in sd]
    if missing:
        raise ConversionError(f"{in_path}: missing {', '.join(missing)}")
    parameters = [(n, as_numpy(sd[n])) for n in expected]
    config = f"model: vgg19\nsource: {os.path.basename(in_path)}\nwidth: {width}\nlayers: features up to conv5_4\n"
    write_checkpoint(out_path, "vgg19", config, parameters, [])
    return {"width": width, "convs": len(layers)}
