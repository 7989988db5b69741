#!/usr/bin/python3
"""PyTorch parity fixtures for the engine's image ops (tests/ops/torch_parity_test.cpp reads them).

Run with Debian's interpreter, which has python3-torch 1.13:  /usr/bin/python3 scripts/make_torch_fixtures.py
It rewrites every file under tests/fixtures/ deterministically (fixed seeds; the tests never import torch).

Each case is one file tests/fixtures/<case>.hfx holding named tensors:
  - inputs (x, w, b, filter, running stats...) and a random upstream gradient gy, drawn in float32;
  - the reference results, computed by torch in float64 from those same float32 values and stored as float64:
    y (forward), gx (input gradient), gw / gb (weight / bias gradients, where the op has them), and
    running_mean_out / running_var_out for the norms that update their running statistics;
  - the op's parameters as int64 or float64 tensors (stride, padding, groups, eps...), so a test reads the
    configuration from the file rather than repeating it.
Computing the reference in float64 means a float32 implementation is compared against the exact answer (to
float64 rounding), so the tolerance measures only its own rounding; a float64 run must match to ~1e-12.

Binary format (all integers little-endian):
  file    := magic count tensor{count}
  magic   := the 8 bytes b"HFFIXT01"
  count   := uint32, the number of tensors
  tensor  := name_len:uint16  name:utf-8[name_len]  dtype:uint8  ndim:uint8  dims:int64[ndim]  data
  dtype   := 0 float32 | 1 float64 | 2 int64
  data    := prod(dims) elements of dtype, little-endian, row-major (C order); a 0-d tensor holds one element
Nothing follows the last tensor.
"""

import functools
import os
import struct
import sys

import numpy as np
import torch
import torch.nn.functional as F

MAGIC = b"HFFIXT01"
DTYPES = {np.dtype("float32"): 0, np.dtype("float64"): 1, np.dtype("int64"): 2}
OUT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures")


def write_fixture(name, tensors):
    path = os.path.join(OUT_DIR, name + ".hfx")
    with open(path, "wb") as f:
        f.write(MAGIC)
        f.write(struct.pack("<I", len(tensors)))
        for key, value in tensors.items():
            a = value.detach().cpu().numpy() if isinstance(value, torch.Tensor) else np.asarray(value)
            if a.dtype not in DTYPES:
                raise ValueError(f"{name}/{key}: unsupported dtype {a.dtype}")
            a = np.array(a, order="C", copy=True)  # (ascontiguousarray would make 0-d arrays 1-d)
            kb = key.encode("utf-8")
            f.write(struct.pack("<H", len(kb)))
            f.write(kb)
            f.write(struct.pack("<BB", DTYPES[a.dtype], a.ndim))
            f.write(struct.pack(f"<{a.ndim}q", *a.shape))
            f.write(a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes())
    return path


def ints(*v):
    return np.array(v, dtype=np.int64)


def f64(*v):
    return np.array(v, dtype=np.float64)


class Case:
    """Inputs drawn in float32 with a per-case seed; results computed in float64."""

    def __init__(self, seed):
        self.gen = torch.Generator().manual_seed(seed)

    def randn(self, *shape, scale=1.0):
        return (torch.randn(*shape, generator=self.gen) * scale).float()

    def rand(self, *shape, lo=0.0, hi=1.0):
        return (lo + (hi - lo) * torch.rand(*shape, generator=self.gen)).float()


def run(fn, diff, extra=None):
    """fn(*float64 tensors) -> y; diff: {name: float32 tensor}, all differentiated. Returns y, grads, gy."""
    leaves = {k: v.double().requires_grad_(True) for k, v in diff.items()}
    y = fn(**leaves, **(extra or {}))
    return y, leaves


def finish(case, y, leaves, grad_names):
    gy = case.randn(*y.shape)
    grads = torch.autograd.grad(y, [leaves[k] for k in grad_names], gy.double())
    out = {"gy": gy, "y": y.detach()}
    for k, g in zip(grad_names, grads):
        out["g" + k] = g
    return out


# --- convolution -------------------------------------------------------------------------------------------------

def conv2d_case(name, seed, n, cin, h, w_, cout, kh, kw, stride, padding, dilation, groups, bias):
    c = Case(seed)
    x = c.randn(n, cin, h, w_)
    w = c.randn(cout, cin // groups, kh, kw, scale=0.5)
    diff = {"x": x, "w": w}
    if bias:
        diff["b"] = c.randn(cout)
    y, leaves = run(lambda x, w, b=None: F.conv2d(x, w, b, stride, padding, dilation, groups), diff)
    data = {**diff, **finish(c, y, leaves, list(diff))}
    data.update(stride=ints(*stride), padding=ints(*padding), dilation=ints(*dilation), groups=ints(groups))
    write_fixture(name, data)


def conv_transpose2d_case(name, seed, n, cin, h, w_, cout_per_group, kh, kw, stride, padding, output_padding,
                          groups, dilation, bias):
    c = Case(seed)
    x = c.randn(n, cin, h, w_)
    w = c.randn(cin, cout_per_group, kh, kw, scale=0.5)
    diff = {"x": x, "w": w}
    if bias:
        diff["b"] = c.randn(cout_per_group * groups)
    y, leaves = run(lambda x, w, b=None: F.conv_transpose2d(x, w, b, stride, padding, output_padding, groups,
                                                            dilation), diff)
    data = {**diff, **finish(c, y, leaves, list(diff))}
    data.update(stride=ints(*stride), padding=ints(*padding), output_padding=ints(*output_padding),
                groups=ints(groups), dilation=ints(*dilation))
    write_fixture(name, data)


# --- pooling -----------------------------------------------------------------------------------------------------

def avg_pool_case(name, seed, shape, kernel, stride, padding, count_include_pad, ceil_mode=False):
    c = Case(seed)
    x = c.randn(*shape)
    y, leaves = run(lambda x: F.avg_pool2d(x, kernel, stride, padding, ceil_mode=ceil_mode,
                                           count_include_pad=count_include_pad), {"x": x})
    data = {"x": x, **finish(c, y, leaves, ["x"])}
    data.update(kernel=ints(*kernel), stride=ints(*stride), padding=ints(*padding),
                count_include_pad=ints(int(count_include_pad)), ceil_mode=ints(int(ceil_mode)))
    write_fixture(name, data)


def max_pool_case(name, seed, shape, kernel, stride, padding, ceil_mode=False, ties=False):
    """ties: integer-valued input, clamped below at 0 (as after a ReLU), so windows hold equal maxima and the
    tie-breaking rule (torch: the first maximum in row-major window order) decides where gradients go."""
    c = Case(seed)
    x = c.randn(*shape)
    if ties:
        x = torch.clamp(torch.round(x * 1.5), min=0.0)
    y, leaves = run(lambda x: F.max_pool2d(x, kernel, stride, padding, ceil_mode=ceil_mode), {"x": x})
    data = {"x": x, **finish(c, y, leaves, ["x"])}
    data.update(kernel=ints(*kernel), stride=ints(*stride), padding=ints(*padding), ceil_mode=ints(int(ceil_mode)))
    write_fixture(name, data)


# --- FIR resampling (StyleGAN2-ADA's reference implementation, torch_utils/ops/upfirdn2d.py) ------------------------

def upfirdn2d_ref(x, f, up=(1, 1), down=(1, 1), padding=(0, 0, 0, 0), flip_filter=False, gain=1):
    """_upfirdn2d_ref for a 2-D filter, up = (upx, upy), down = (downx, downy): zero-insertion upsampling, pad (or
    crop, where negative), depthwise conv2d with the flipped (true convolution) filter times gain, then keep every
    down-th pixel."""
    n, ch, ih, iw = x.shape
    upx, upy = up
    downx, downy = down
    padx0, padx1, pady0, pady1 = padding
    x = x.reshape([n, ch, ih, 1, iw, 1])
    x = F.pad(x, [0, upx - 1, 0, 0, 0, upy - 1])
    x = x.reshape([n, ch, ih * upy, iw * upx])
    x = F.pad(x, [max(padx0, 0), max(padx1, 0), max(pady0, 0), max(pady1, 0)])
    x = x[:, :, max(-pady0, 0): x.shape[2] - max(-pady1, 0), max(-padx0, 0): x.shape[3] - max(-padx1, 0)]
    f = f * (gain ** (f.ndim / 2))
    f = f.to(x.dtype)
    if not flip_filter:
        f = f.flip(list(range(f.ndim)))
    f = f[np.newaxis, np.newaxis].repeat([ch, 1] + [1] * f.ndim)
    x = F.conv2d(x, f, groups=ch)
    return x[:, :, ::downy, ::downx]


def upfirdn2d_case(name, seed, shape, filt, up, down, padding, flip_filter, gain):
    """up, down: an int (both axes) or (x, y); stored as (x, y)."""
    c = Case(seed)
    x = c.randn(*shape)
    filt = filt.float()
    up = (up, up) if isinstance(up, int) else up
    down = (down, down) if isinstance(down, int) else down
    y, leaves = run(lambda x: upfirdn2d_ref(x, filt.double(), up, down, padding, flip_filter, gain), {"x": x})
    data = {"x": x, "filter": filt, **finish(c, y, leaves, ["x"])}
    data.update(up=ints(*up), down=ints(*down), padding=ints(*padding), flip_filter=ints(int(flip_filter)),
                gain=f64(gain))
    write_fixture(name, data)


def setup_filter_1331():
    f1 = torch.tensor([1.0, 3.0, 3.0, 1.0], dtype=torch.float64)
    f2 = torch.outer(f1, f1)
    return f2 / f2.sum()


# --- resizing and pixel shuffle ----------------------------------------------------------------------------------

def resize_case(name, seed, shape, size, mode):
    c = Case(seed)
    x = c.randn(*shape)
    kw = {"align_corners": False} if mode == "bilinear" else {}
    y, leaves = run(lambda x: F.interpolate(x, size=size, mode=mode, **kw), {"x": x})
    data = {"x": x, **finish(c, y, leaves, ["x"])}
    data.update(size=ints(*size))
    write_fixture(name, data)


def shuffle_case(name, seed, shape, r, unshuffle):
    c = Case(seed)
    x = c.randn(*shape)
    op = F.pixel_unshuffle if unshuffle else F.pixel_shuffle
    y, leaves = run(lambda x: op(x, r), {"x": x})
    data = {"x": x, **finish(c, y, leaves, ["x"])}
    data.update(factor=ints(r))
    write_fixture(name, data)


# --- normalisation -----------------------------------------------------------------------------------------------

def batch_norm_case(name, seed, shape, training, affine, track, momentum=0.1, eps=1e-5):
    c = Case(seed)
    ch = shape[1]
    x = c.randn(*shape, scale=1.5) + 0.3
    diff = {"x": x}
    if affine:
        diff["w"] = c.rand(ch, lo=0.5, hi=1.5)
        diff["b"] = c.randn(ch)
    stats = {}
    if track:
        stats = {"running_mean": c.randn(ch, scale=0.5), "running_var": c.rand(ch, lo=0.5, hi=2.0)}
    rm = stats["running_mean"].double().clone() if track else None
    rv = stats["running_var"].double().clone() if track else None
    y, leaves = run(lambda x, w=None, b=None: F.batch_norm(x, rm, rv, w, b, training, momentum, eps), diff)
    data = {**diff, **stats, **finish(c, y, leaves, list(diff))}
    if track:
        data.update(running_mean_out=rm, running_var_out=rv)
    data.update(training=ints(int(training)), momentum=f64(momentum), eps=f64(eps))
    write_fixture(name, data)


def instance_norm_case(name, seed, shape, affine, track, momentum=0.1, eps=1e-5):
    c = Case(seed)
    ch = shape[1]
    x = c.randn(*shape, scale=1.5) - 0.2
    diff = {"x": x}
    if affine:
        diff["w"] = c.rand(ch, lo=0.5, hi=1.5)
        diff["b"] = c.randn(ch)
    stats = {}
    if track:
        stats = {"running_mean": c.randn(ch, scale=0.5), "running_var": c.rand(ch, lo=0.5, hi=2.0)}
    rm = stats["running_mean"].double().clone() if track else None
    rv = stats["running_var"].double().clone() if track else None
    y, leaves = run(lambda x, w=None, b=None: F.instance_norm(x, rm, rv, w, b, True, momentum, eps), diff)
    data = {**diff, **stats, **finish(c, y, leaves, list(diff))}
    if track:
        data.update(running_mean_out=rm, running_var_out=rv)
    data.update(use_input_stats=ints(1), momentum=f64(momentum), eps=f64(eps))
    write_fixture(name, data)


def block_case(name, seed):
    """conv2d 3x3 (padding 1, bias) -> instance_norm (no affine) -> leaky_relu(0.2) -> avg_pool2d 2x2."""
    c = Case(seed)
    x = c.randn(2, 3, 8, 8)
    w = c.randn(4, 3, 3, 3, scale=0.4)
    b = c.randn(4)

    def block(x, w, b):
        h = F.conv2d(x, w, b, 1, 1)
        h = F.instance_norm(h, eps=1e-5)
        h = F.leaky_relu(h, 0.2)
        return F.avg_pool2d(h, 2)

    diff = {"x": x, "w": w, "b": b}
    y, leaves = run(block, diff)
    data = {**diff, **finish(c, y, leaves, list(diff))}
    # Second order, as an R1-style penalty: r1 = sum(gx^2) with gx = d<y, gy>/dx, and r1's gradients.
    gx, = torch.autograd.grad(block(**leaves), leaves["x"], data["gy"].double(), create_graph=True)
    r1 = gx.square().sum()
    r1_grads = torch.autograd.grad(r1, [leaves["x"], leaves["w"], leaves["b"]], allow_unused=True)
    data["r1"] = r1.detach()
    for k, g in zip(["x", "w", "b"], r1_grads):
        data["r1_g" + k] = g if g is not None else torch.zeros_like(leaves[k])
    data.update(negative_slope=f64(0.2), eps=f64(1e-5))
    write_fixture(name, data)


# --- mesh convolution: the part encoder of Aliari et al. 2023 (src/models/neural_face.py; spec 2.1, 2.2) ----------

def grid_faces(nx, ny):
    """Two triangles per cell of an nx x ny vertex grid, vertex index y * nx + x."""
    faces = []
    for y in range(ny - 1):
        for x in range(nx - 1):
            a, b, c, d = y * nx + x, y * nx + x + 1, (y + 1) * nx + x, (y + 1) * nx + x + 1
            faces += [(a, b, d), (a, d, c)]
    return np.array(faces, dtype=np.int64)


def cheb_laplacian(num_vertices, faces):
    """PyTorch Geometric's ChebConv operator with normalization='sym', lambda_max=2: 2L/lambda_max - I with
    L = I - D^-1/2 A D^-1/2, i.e. -D^-1/2 A D^-1/2, A the 0/1 adjacency of the faces' edges."""
    a = torch.zeros(num_vertices, num_vertices, dtype=torch.float64)
    for f in faces:
        for k in range(3):
            i, j = int(f[k]), int(f[(k + 1) % 3])
            if i != j:
                a[i, j] = a[j, i] = 1.0
    d = a.sum(1)
    s = torch.where(d > 0, d.rsqrt(), torch.zeros_like(d))
    return -(s[:, None] * a * s[None, :])


def cheb_conv(x, lap, weights, bias):
    """PyG ChebConv: sum_k T_k(L~) x lins[k].weight^T + bias, T_0 = x, T_1 = L~x, T_k = 2L~T_{k-1} - T_{k-2}."""
    t_prev, t = x, lap @ x
    out = x @ weights[0].T
    if len(weights) > 1:
        out = out + t @ weights[1].T
    for w in weights[2:]:
        t_prev, t = t, 2 * (lap @ t) - t_prev
        out = out + t @ w.T
    return out + bias


def part_encoder_case(name, seed):
    """2 x [ChebConv (K = 3) -> ELU -> down-sample by selection], flatten (vertex-major), linear mu and log sigma^2,
    on a 5 x 4 grid kept to 10 then 5 vertices. Stored: the meshes (faces per level, kept vertex indices), x, the
    parameters under their state-dict names, mu and logvar, and the gradients of <mu, gmu> + <logvar, glogvar>."""
    c = Case(seed)
    faces0 = grid_faces(5, 4)                          # 20 vertices
    kept0 = ints(0, 2, 4, 5, 7, 9, 10, 12, 15, 19)     # level 1: 10 of them, meshed as a 5 x 2 grid (any mesh
    # serves: the case checks the operators and the block, not a decimation)
    faces1 = grid_faces(5, 2)
    kept1 = ints(0, 2, 4, 6, 8)                        # level 2: 5 vertices, a strip
    faces2 = np.array([(0, 1, 2), (2, 3, 4)], dtype=np.int64)
    K, channels, latent, B = 3, [3, 4, 5], 2, 2
    laps = [cheb_laplacian(20, faces0), cheb_laplacian(10, faces1)]
    kept = [kept0, kept1]
    diff = {"x": c.randn(B, 20, 3)}
    for l in range(2):
        for k in range(K):
            diff[f"convs.{l}.lins.{k}.weight"] = c.randn(channels[l + 1], channels[l], scale=0.5)
        diff[f"convs.{l}.bias"] = c.randn(channels[l + 1], scale=0.5)
    flat = 5 * channels[-1]
    for head in ("mu", "logvar"):
        diff[f"{head}.weight"] = c.randn(latent, flat, scale=0.3)
        diff[f"{head}.bias"] = c.randn(latent, scale=0.3)

    leaves = {k: v.double().requires_grad_(True) for k, v in diff.items()}
    h = leaves["x"]
    for l in range(2):
        ws = [leaves[f"convs.{l}.lins.{k}.weight"] for k in range(K)]
        h = F.elu(cheb_conv(h, laps[l], ws, leaves[f"convs.{l}.bias"]))[:, torch.from_numpy(kept[l])]
    h = h.reshape(B, -1)
    mu = F.linear(h, leaves["mu.weight"], leaves["mu.bias"])
    logvar = F.linear(h, leaves["logvar.weight"], leaves["logvar.bias"])
    gmu, glogvar = c.randn(B, latent), c.randn(B, latent)
    grads = torch.autograd.grad((mu * gmu.double()).sum() + (logvar * glogvar.double()).sum(), list(leaves.values()))
    data = dict(diff)
    data.update(faces0=faces0, faces1=faces1, faces2=faces2, kept0=kept0, kept1=kept1, K=ints(K),
                mu=mu.detach(), logvar=logvar.detach(), gmu=gmu, glogvar=glogvar)
    for k, g in zip(leaves, grads):
        data["grad:" + k] = g
    write_fixture(name, data)


# --- pix2pix U-Net and SPADE multi-scale discriminator (spec 4.2, 4.3) ------------------------------------------
# The classes below are junyanz/pytorch-CycleGAN-and-pix2pix models/networks.py UnetGenerator /
# UnetSkipConnectionBlock and NVlabs/SPADE models/networks/discriminator.py MultiscaleDiscriminator /
# NLayerDiscriminator with normalization.py get_nonspade_norm_layer, written out as there (same module tree, so the
# same state-dict names), reduced to the options the tests use.

class UnetSkipConnectionBlock(torch.nn.Module):
    def __init__(self, outer_nc, inner_nc, input_nc=None, submodule=None, outermost=False, innermost=False,
                 norm_layer=torch.nn.BatchNorm2d, use_dropout=False):
        super().__init__()
        self.outermost = outermost
        use_bias = norm_layer is not torch.nn.BatchNorm2d
        if input_nc is None:
            input_nc = outer_nc
        downconv = torch.nn.Conv2d(input_nc, inner_nc, kernel_size=4, stride=2, padding=1, bias=use_bias)
        downrelu = torch.nn.LeakyReLU(0.2, True)
        downnorm = norm_layer(inner_nc)
        uprelu = torch.nn.ReLU(True)
        upnorm = norm_layer(outer_nc)
        if outermost:
            upconv = torch.nn.ConvTranspose2d(inner_nc * 2, outer_nc, kernel_size=4, stride=2, padding=1)
            down = [downconv]
            up = [uprelu, upconv, torch.nn.Tanh()]
            model = down + [submodule] + up
        elif innermost:
            upconv = torch.nn.ConvTranspose2d(inner_nc, outer_nc, kernel_size=4, stride=2, padding=1, bias=use_bias)
            down = [downrelu, downconv]
            up = [uprelu, upconv, upnorm]
            model = down + up
        else:
            upconv = torch.nn.ConvTranspose2d(inner_nc * 2, outer_nc, kernel_size=4, stride=2, padding=1,
                                              bias=use_bias)
            down = [downrelu, downconv, downnorm]
            up = [uprelu, upconv, upnorm]
            model = down + [submodule] + up + ([torch.nn.Dropout(0.5)] if use_dropout else [])
        self.model = torch.nn.Sequential(*model)

    def forward(self, x):
        if self.outermost:
            return self.model(x)
        return torch.cat([x, self.model(x)], 1)


class UnetGenerator(torch.nn.Module):
    def __init__(self, input_nc, output_nc, num_downs, ngf, norm_layer):
        super().__init__()
        unet_block = UnetSkipConnectionBlock(ngf * 8, ngf * 8, submodule=None, norm_layer=norm_layer, innermost=True)
        for _ in range(num_downs - 5):
            unet_block = UnetSkipConnectionBlock(ngf * 8, ngf * 8, submodule=unet_block, norm_layer=norm_layer)
        unet_block = UnetSkipConnectionBlock(ngf * 4, ngf * 8, submodule=unet_block, norm_layer=norm_layer)
        unet_block = UnetSkipConnectionBlock(ngf * 2, ngf * 4, submodule=unet_block, norm_layer=norm_layer)
        unet_block = UnetSkipConnectionBlock(ngf, ngf * 2, submodule=unet_block, norm_layer=norm_layer)
        self.model = UnetSkipConnectionBlock(output_nc, ngf, input_nc=input_nc, submodule=unet_block, outermost=True,
                                             norm_layer=norm_layer)

    def forward(self, x):
        return self.model(x)


def spade_norm_layer(norm_type):
    def add_norm_layer(layer):
        subnorm_type = norm_type
        if norm_type.startswith("spectral"):
            layer = torch.nn.utils.spectral_norm(layer)
            subnorm_type = norm_type[len("spectral"):]
        if subnorm_type == "none" or len(subnorm_type) == 0:
            return layer
        if getattr(layer, "bias", None) is not None:
            delattr(layer, "bias")
            layer.register_parameter("bias", None)
        assert subnorm_type == "instance"
        return torch.nn.Sequential(layer, torch.nn.InstanceNorm2d(layer.weight.size(0), affine=False))
    return add_norm_layer


class NLayerDiscriminator(torch.nn.Module):
    def __init__(self, input_nc, ndf, n_layers_D, norm_D):
        super().__init__()
        kw = 4
        padw = int(np.ceil((kw - 1.0) / 2))
        nf = ndf
        norm_layer = spade_norm_layer(norm_D)
        sequence = [[torch.nn.Conv2d(input_nc, nf, kernel_size=kw, stride=2, padding=padw),
                     torch.nn.LeakyReLU(0.2, False)]]
        for n in range(1, n_layers_D):
            nf_prev = nf
            nf = min(nf * 2, 512)
            stride = 1 if n == n_layers_D - 1 else 2
            sequence += [[norm_layer(torch.nn.Conv2d(nf_prev, nf, kernel_size=kw, stride=stride, padding=padw)),
                          torch.nn.LeakyReLU(0.2, False)]]
        sequence += [[torch.nn.Conv2d(nf, 1, kernel_size=kw, stride=1, padding=padw)]]
        for n in range(len(sequence)):
            self.add_module("model" + str(n), torch.nn.Sequential(*sequence[n]))

    def forward(self, x):
        results = [x]
        for submodel in self.children():
            results.append(submodel(results[-1]))
        return results[1:]


class MultiscaleDiscriminator(torch.nn.Module):
    def __init__(self, input_nc, num_D, ndf, n_layers_D, norm_D):
        super().__init__()
        for i in range(num_D):
            self.add_module("discriminator_%d" % i, NLayerDiscriminator(input_nc, ndf, n_layers_D, norm_D))

    def forward(self, x):
        result = []
        for D in self.children():
            result.append(D(x))
            x = F.avg_pool2d(x, kernel_size=3, stride=2, padding=[1, 1], count_include_pad=False)
        return result


def module_case(name, seed, net, x, outputs_of):
    """net in float64 and training mode with its torch init (seeded); stored: x, the state dict before the forward
    (parameters and buffers, float32-rounded values the float64 net also uses), every output, upstream gradients
    g:<i> and the gradients grad:<name> of sum_i <out_i, g_i> in x and every parameter, and the buffers after the
    forward (after:<name>: running statistics, spectral-norm u and v)."""
    c = Case(seed)
    with torch.no_grad():
        for t in list(net.parameters()) + list(net.buffers()):
            if t.is_floating_point():
                t.copy_(t.float().double())
    state = {k: v.detach().clone() for k, v in net.state_dict().items()}
    x = x.double().requires_grad_(True)
    outs = outputs_of(net(x))
    gs = [c.randn(*o.shape) for o in outs]
    params = dict(net.named_parameters())
    objective = sum((o * g.double()).sum() for o, g in zip(outs, gs))
    grads = torch.autograd.grad(objective, [x] + list(params.values()))
    data = {"x": x.detach()}
    for k, v in state.items():
        data[k] = v if v.is_floating_point() else v.to(torch.int64)
    for i, (o, g) in enumerate(zip(outs, gs)):
        data[f"out:{i}"] = o.detach()
        data[f"g:{i}"] = g
    for k, g in zip(["x"] + list(params), grads):
        data["grad:" + k] = g
    for k, v in net.state_dict().items():
        if v.is_floating_point() and k not in params:
            data["after:" + k] = v.detach()
    data["num_outputs"] = ints(len(outs))
    write_fixture(name, data)


def pix2pix_cases():
    torch.manual_seed(1001)
    unet = UnetGenerator(3, 2, 5, 2, torch.nn.BatchNorm2d).double().train()
    x = Case(1002).randn(2, 3, 32, 32)
    module_case("unet_batch_depth5", 1003, unet, x, lambda y: [y])
    torch.manual_seed(1011)
    norm = functools.partial(torch.nn.InstanceNorm2d, affine=False, track_running_stats=False)
    unet = UnetGenerator(4, 3, 5, 2, norm).double().train()
    x = Case(1012).randn(1, 4, 32, 32)
    module_case("unet_instance_depth5", 1013, unet, x, lambda y: [y])
    torch.manual_seed(1021)
    disc = MultiscaleDiscriminator(5, 2, 2, 4, "spectralinstance").double().train()
    x = Case(1022).randn(2, 5, 16, 16)
    module_case("multiscale_discriminator", 1023, disc, x, lambda outs: [f for scale in outs for f in scale])


def main():
    os.makedirs(OUT_DIR, exist_ok=True)
    for old in os.listdir(OUT_DIR):
        if old.endswith(".hfx"):
            os.remove(os.path.join(OUT_DIR, old))
    torch.set_num_threads(1)

    # conv2d(name, seed, n, cin, h, w, cout, kh, kw, stride, padding, dilation, groups, bias)
    conv2d_case("conv2d_basic", 101, 2, 3, 7, 7, 4, 3, 3, (1, 1), (1, 1), (1, 1), 1, True)
    conv2d_case("conv2d_stride2", 102, 2, 3, 8, 8, 5, 3, 3, (2, 2), (1, 1), (1, 1), 1, True)
    conv2d_case("conv2d_dilation", 103, 1, 2, 9, 9, 3, 3, 3, (1, 1), (2, 2), (2, 2), 1, False)
    conv2d_case("conv2d_groups", 104, 2, 4, 6, 6, 6, 3, 3, (1, 1), (0, 0), (1, 1), 2, True)
    conv2d_case("conv2d_depthwise", 105, 2, 4, 6, 6, 4, 3, 3, (1, 1), (1, 1), (1, 1), 4, True)
    conv2d_case("conv2d_asymmetric", 106, 1, 3, 7, 6, 2, 3, 2, (2, 1), (1, 0), (1, 2), 1, True)
    conv2d_case("conv2d_1x1", 107, 2, 8, 5, 5, 4, 1, 1, (1, 1), (0, 0), (1, 1), 1, True)
    conv2d_case("conv2d_stem_stride2", 108, 1, 3, 9, 9, 8, 5, 5, (2, 2), (2, 2), (1, 1), 1, False)

    # conv_transpose2d(name, seed, n, cin, h, w, cout/groups, kh, kw, stride, padding, output_padding, groups,
    #                  dilation, bias)
    conv_transpose2d_case("conv_transpose2d_stride2", 201, 2, 4, 5, 5, 3, 3, 3, (2, 2), (1, 1), (1, 1), 1, (1, 1),
                          True)
    conv_transpose2d_case("conv_transpose2d_groups", 202, 1, 4, 4, 4, 2, 3, 3, (2, 2), (0, 0), (0, 0), 2, (1, 1),
                          True)
    conv_transpose2d_case("conv_transpose2d_k4s2", 203, 1, 3, 4, 4, 2, 4, 4, (2, 2), (1, 1), (0, 0), 1, (1, 1),
                          False)
    conv_transpose2d_case("conv_transpose2d_asymmetric", 204, 1, 2, 4, 5, 3, 3, 2, (2, 1), (1, 0), (1, 0), 1,
                          (1, 2), True)

    avg_pool_case("avg_pool2d_k2", 301, (2, 3, 6, 6), (2, 2), (2, 2), (0, 0), True)
    avg_pool_case("avg_pool2d_pad_include", 302, (1, 2, 7, 7), (3, 3), (2, 2), (1, 1), True)
    avg_pool_case("avg_pool2d_pad_exclude", 303, (1, 2, 7, 7), (3, 3), (2, 2), (1, 1), False)
    avg_pool_case("avg_pool2d_asymmetric", 304, (1, 2, 7, 8), (3, 2), (2, 1), (1, 0), False)
    max_pool_case("max_pool2d_k2", 311, (2, 3, 6, 6), (2, 2), (2, 2), (0, 0))
    max_pool_case("max_pool2d_pad", 312, (1, 2, 7, 7), (3, 3), (2, 2), (1, 1))
    # ceil_mode: the last window starts inside the (padded) input and hangs over its end.
    avg_pool_case("avg_pool2d_ceil_include", 305, (1, 2, 6, 6), (3, 3), (2, 2), (1, 1), True, ceil_mode=True)
    avg_pool_case("avg_pool2d_ceil_exclude", 306, (1, 2, 6, 7), (3, 3), (2, 2), (1, 1), False, ceil_mode=True)
    avg_pool_case("avg_pool2d_ceil_nopad", 307, (1, 2, 7, 6), (2, 2), (2, 2), (0, 0), True, ceil_mode=True)
    max_pool_case("max_pool2d_ceil", 313, (1, 2, 6, 7), (3, 3), (2, 2), (1, 1), ceil_mode=True)
    max_pool_case("max_pool2d_ties_overlap", 314, (1, 2, 7, 7), (3, 3), (2, 2), (1, 1), ties=True)
    max_pool_case("max_pool2d_ties_k2", 315, (1, 2, 6, 6), (2, 2), (2, 2), (0, 0), ties=True)

    f1331 = setup_filter_1331()
    # StyleGAN2-ADA upsample2d(up=2): padding (pad0, pad1) = ((4 - 2 + 1) // 2 + 1, (4 - 2) // 2), gain up^2.
    upfirdn2d_case("upfirdn2d_up2", 401, (1, 3, 5, 5), f1331, 2, 1, (2, 1, 2, 1), False, 4.0)
    # downsample2d(down=2): padding ((4 - 2 + 1) // 2, (4 - 2) // 2) = (1, 1), gain 1.
    upfirdn2d_case("upfirdn2d_down2", 402, (1, 3, 8, 8), f1331, 1, 2, (1, 1, 1, 1), False, 1.0)
    # Non-symmetric filters, so the flip convention and the x/y padding order are pinned down too.
    g = Case(403)
    asym = g.rand(3, 3, lo=0.1, hi=1.0).double()
    upfirdn2d_case("upfirdn2d_asym_up2", 404, (1, 2, 4, 5), asym, 2, 1, (1, 2, 0, 1), False, 2.0)
    asym2 = g.rand(3, 4, lo=0.1, hi=1.0).double()
    upfirdn2d_case("upfirdn2d_asym_flip_down2", 405, (1, 2, 7, 8), asym2, 1, 2, (2, 1, 1, 2), True, 1.0)
    # Negative padding crops; per-axis factors (upx, upy), (downx, downy).
    upfirdn2d_case("upfirdn2d_crop", 406, (1, 2, 5, 6), asym, 2, 1, (-1, 2, 1, -2), False, 1.5)
    upfirdn2d_case("upfirdn2d_per_axis", 407, (1, 2, 6, 5), asym2, (2, 1), (1, 2), (1, 2, 2, 0), False, 1.0)

    resize_case("resize_bilinear_up", 501, (1, 2, 4, 5), (7, 9), "bilinear")
    resize_case("resize_bilinear_down", 502, (1, 2, 8, 9), (5, 4), "bilinear")
    resize_case("resize_nearest_up", 503, (1, 2, 4, 5), (7, 9), "nearest")
    resize_case("resize_nearest_down", 504, (1, 2, 8, 9), (5, 4), "nearest")
    resize_case("resize_bilinear_up2", 505, (1, 2, 4, 5), (8, 10), "bilinear")
    resize_case("resize_nearest_up2", 506, (1, 2, 4, 5), (8, 10), "nearest")
    # Ratios whose float32 scale (in / out rounded) lands just off an integer source index.
    resize_case("resize_nearest_odd", 507, (1, 1, 10, 7), (6, 12), "nearest")
    resize_case("resize_nearest_odd2", 508, (1, 1, 26, 39), (22, 33), "nearest")
    resize_case("resize_bilinear_odd", 509, (1, 1, 10, 7), (6, 12), "bilinear")
    shuffle_case("pixel_shuffle", 511, (2, 8, 3, 2), 2, False)
    shuffle_case("pixel_unshuffle", 512, (2, 2, 6, 4), 2, True)

    batch_norm_case("batch_norm_train_affine", 601, (4, 3, 3, 3), True, True, True)
    batch_norm_case("batch_norm_train_plain", 602, (3, 2, 4, 4), True, False, False)
    batch_norm_case("batch_norm_eval_affine", 603, (2, 3, 3, 4), False, True, True)
    batch_norm_case("batch_norm_eval_plain", 604, (2, 3, 3, 4), False, False, True)
    batch_norm_case("batch_norm_train_2d", 605, (6, 4), True, True, True, momentum=0.3, eps=1e-3)
    instance_norm_case("instance_norm_affine", 701, (2, 3, 5, 5), True, True)
    instance_norm_case("instance_norm_plain", 702, (2, 3, 4, 6), False, False)

    block_case("block_conv_in_lrelu_pool", 801)
    part_encoder_case("part_encoder_block", 901)
    pix2pix_cases()

    total = sum(os.path.getsize(os.path.join(OUT_DIR, p)) for p in os.listdir(OUT_DIR))
    print(f"wrote {len(os.listdir(OUT_DIR))} fixtures, {total} bytes, to {os.path.normpath(OUT_DIR)}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
