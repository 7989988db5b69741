"""pytorch-fid's FID Inception-v3, built on Debian's python3-torchvision, and headforge's deterministic random weights.

Shared by scripts/make_inception_fixtures.py (parity fixtures) and scripts/convert_weights.py (the layout check).
The network is mseitzer/pytorch-fid src/pytorch_fid/inception.py's fid_inception_v3(): torchvision's Inception3
(1,008 classes, no aux logits) with Mixed_5b-5d, 6b-6e, 7b and 7c replaced by the FID blocks, whose branch_pool
average pool leaves the padding out of the divisor (Mixed_7c: a max pool). forward() is InceptionV3's with
resize_input and normalize_input: bilinear resize to 299 (align_corners False), 2x - 1, pool3 features.
random_weights() is models/inception/random_weights.h, in numpy, bit for bit.
"""

import numpy as np
import torch
import torch.nn.functional as F
from torchvision.models import inception as tvi

GOLDEN = np.uint64(0x9E3779B97F4A7C15)


class FIDInceptionA(tvi.InceptionA):
    def forward(self, x):
        branch1x1 = self.branch1x1(x)
        branch5x5 = self.branch5x5_2(self.branch5x5_1(x))
        branch3x3dbl = self.branch3x3dbl_3(self.branch3x3dbl_2(self.branch3x3dbl_1(x)))
        branch_pool = F.avg_pool2d(x, kernel_size=3, stride=1, padding=1, count_include_pad=False)
        branch_pool = self.branch_pool(branch_pool)
        return torch.cat([branch1x1, branch5x5, branch3x3dbl, branch_pool], 1)


class FIDInceptionC(tvi.InceptionC):
    def forward(self, x):
        branch1x1 = self.branch1x1(x)
        branch7x7 = self.branch7x7_3(self.branch7x7_2(self.branch7x7_1(x)))
        branch7x7dbl = self.branch7x7dbl_1(x)
        branch7x7dbl = self.branch7x7dbl_2(branch7x7dbl)
        branch7x7dbl = self.branch7x7dbl_3(branch7x7dbl)
        branch7x7dbl = self.branch7x7dbl_4(branch7x7dbl)
        branch7x7dbl = self.branch7x7dbl_5(branch7x7dbl)
        branch_pool = F.avg_pool2d(x, kernel_size=3, stride=1, padding=1, count_include_pad=False)
        branch_pool = self.branch_pool(branch_pool)
        return torch.cat([branch1x1, branch7x7, branch7x7dbl, branch_pool], 1)


class FIDInceptionE_1(tvi.InceptionE):
    def pool(self, x):
        return F.avg_pool2d(x, kernel_size=3, stride=1, padding=1, count_include_pad=False)

    def forward(self, x):
        branch1x1 = self.branch1x1(x)
        branch3x3 = self.branch3x3_1(x)
        branch3x3 = torch.cat([self.branch3x3_2a(branch3x3), self.branch3x3_2b(branch3x3)], 1)
        branch3x3dbl = self.branch3x3dbl_2(self.branch3x3dbl_1(x))
        branch3x3dbl = torch.cat([self.branch3x3dbl_3a(branch3x3dbl), self.branch3x3dbl_3b(branch3x3dbl)], 1)
        branch_pool = self.branch_pool(self.pool(x))
        return torch.cat([branch1x1, branch3x3, branch3x3dbl, branch_pool], 1)


class FIDInceptionE_2(FIDInceptionE_1):
    """pytorch-fid's FIDInceptionE_2: the same forward with a max pool (its upstream code repeats the forward)."""

    def pool(self, x):
        return F.max_pool2d(x, kernel_size=3, stride=1, padding=1)


def fid_inception_v3():
    """pytorch-fid's fid_inception_v3() without the download: the weights are loaded (or filled) afterwards."""
    net = tvi.Inception3(num_classes=1008, aux_logits=False, init_weights=False)
    net.Mixed_5b = FIDInceptionA(192, pool_features=32)
    net.Mixed_5c = FIDInceptionA(256, pool_features=64)
    net.Mixed_5d = FIDInceptionA(288, pool_features=64)
    net.Mixed_6b = FIDInceptionC(768, channels_7x7=128)
    net.Mixed_6c = FIDInceptionC(768, channels_7x7=160)
    net.Mixed_6d = FIDInceptionC(768, channels_7x7=160)
    net.Mixed_6e = FIDInceptionC(768, channels_7x7=192)
    net.Mixed_7b = FIDInceptionE_1(1280)
    net.Mixed_7c = FIDInceptionE_2(2048)
    return net.eval()


def pool3(net, images):
    """pytorch-fid InceptionV3(output_blocks=[3]).forward: images [N, 3, H, W] in [0, 1] -> [N, 2048]."""
    x = F.interpolate(images, size=(299, 299), mode="bilinear", align_corners=False)
    return trunk(net, 2 * x - 1)


def trunk(net, x):
    """The four pytorch-fid blocks on an input already in [-1, 1], then the global average pool."""
    for m in [net.Conv2d_1a_3x3, net.Conv2d_2a_3x3, net.Conv2d_2b_3x3, torch.nn.MaxPool2d(3, 2),
              net.Conv2d_3b_1x1, net.Conv2d_4a_3x3, torch.nn.MaxPool2d(3, 2),
              net.Mixed_5b, net.Mixed_5c, net.Mixed_5d, net.Mixed_6a, net.Mixed_6b, net.Mixed_6c, net.Mixed_6d,
              net.Mixed_6e, net.Mixed_7a, net.Mixed_7b, net.Mixed_7c]:
        x = m(x)
    return F.adaptive_avg_pool2d(x, (1, 1)).flatten(1)


def fnv1a64(s):
    h = 0xCBF29CE484222325
    for c in s.encode("utf-8"):
        h = ((h ^ c) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def splitmix64(z):
    with np.errstate(over="ignore"):
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return z ^ (z >> np.uint64(31))


def random_values(name, shape, seed):
    """models/inception/random_weights.h's values for tensor `name`, float64."""
    n = int(np.prod(shape)) if len(shape) else 1
    key = np.uint64(fnv1a64(name)) ^ np.uint64((seed * 0x9E3779B97F4A7C15) & 0xFFFFFFFFFFFFFFFF)
    with np.errstate(over="ignore"):
        states = key + np.arange(1, n + 1, dtype=np.uint64) * GOLDEN
    u = (splitmix64(states) >> np.uint64(11)).astype(np.float64) * 2.0 ** -53
    if name.endswith(".conv.weight"):
        v = (2.0 * u - 1.0) * np.sqrt(6.0 / float(shape[1] * shape[2] * shape[3]))
    elif name.endswith(".bn.weight") or name.endswith(".bn.running_var"):
        v = 0.5 + u
    elif name.endswith(".bn.bias") or name.endswith(".bn.running_mean"):
        v = (2.0 * u - 1.0) * 0.1
    elif name in ("fc.weight", "fc.bias"):
        v = (2.0 * u - 1.0) * (1.0 / np.sqrt(2048.0))
    else:
        raise ValueError(f"no rule for tensor {name}")
    return v.reshape(shape)


def random_weights(net, seed):
    """Fills net's state dict in place (float32 values, as headforge rounds them), num_batches_tracked = 0."""
    with torch.no_grad():
        for name, t in net.state_dict().items():
            if name.endswith("num_batches_tracked"):
                t.zero_()
            else:
                t.copy_(torch.from_numpy(random_values(name, tuple(t.shape), seed).astype(np.float32)))
    return net
