"""The HTP network (Social-Transmotion style) and its inputs: shared by train_htp.py and evaluate.py htp.

Inputs of a window (common/windows.py), built from the frames the predictor sees only (the last
`obs_frames` observed frames; 2 = momentary observation), all relative to the primary's last
observed position (which is the origin of the prediction):
    obs        (B, To, 2)      primary's observed positions
    pose       (B, To, 24, 3)  primary's SMPL-24 joints, pelvis-relative (zeros where absent)
    pose_valid (B, To)         False where a pose is absent or was filtered out
    nb         (B, M, To, 2)   neighbours' observed positions;  nb_valid (B, M, To)
    gt         (B, Tp, 2)      future positions (training target, never an input)

Model: a cross-modality transformer (CMT) per person over a [CLS] token, one token per observed
position (Linear(2) + time + modality embeddings) and one pose token per observed frame (Linear of
the 24 joints' xyz and visibility flags + time + modality embeddings; a masked joint is zeroed and
flagged invisible, a frame whose joints are all masked has no pose token); masked or absent tokens
are left out of attention. (Social-Transmotion has a token per joint; one per frame is 24 times
cheaper on a CPU and keeps keypoint-level masking.) A social transformer then attends across the
primary's [CLS] and its neighbours' (trajectory only), and a head maps the primary's output to K
futures (B, K, Tp, 2), relative to the last observed position.
"""
import math
import os

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from common.io import DataError, load_torch
from common.readers import read_source
from common.trajectories import rotate
from common.windows import build_windows

JOINTS = 24


def load_windows(path, split, obs_len, pred_len, fps, fmt="auto"):
    """Windows of one split of any source read_source knows (a tracks/poses .npz with a split
    column, an ETH/UCY scene folder with train/val/test subfolders, trajnet/JTA files, ...)."""
    if os.path.isdir(os.path.join(path, split)):           # ETH/UCY leave-one-out layout
        path = os.path.join(path, split)
    tracks = read_source(path, fmt, split)
    return build_windows(tracks, obs_len, pred_len, fps, split=split, path=path)


def make_inputs(w, idx, obs_frames, use_pose=True):
    """Tensors of windows `idx`, from the last `obs_frames` observed frames only (see above)."""
    seen = slice(-obs_frames, None)
    obs = torch.as_tensor(w["obs"][idx][:, seen], dtype=torch.float32)           # (B, To, 2)
    origin = obs[:, -1:].clone()                                                  # (B, 1, 2)
    B, To = obs.shape[:2]
    if use_pose and "obs_pose" in w:
        pose = torch.as_tensor(w["obs_pose"][idx][:, seen], dtype=torch.float32)  # (B, To, 24, 3)
        pose_valid = torch.as_tensor(w["obs_pose_valid"][idx][:, seen])
        pose = torch.where(pose_valid[..., None, None], pose, torch.zeros(()))
    else:
        pose, pose_valid = torch.zeros(B, To, JOINTS, 3), torch.zeros(B, To, dtype=torch.bool)
    nb_valid = torch.as_tensor(w["neighbours_valid"][idx][:, :, seen])            # (B, M, To)
    nb = torch.as_tensor(w["neighbours"][idx][:, :, seen], dtype=torch.float32) - origin[:, None]
    nb = torch.where(nb_valid[..., None], nb, torch.zeros(()))
    gt = torch.as_tensor(w["pred"][idx], dtype=torch.float32) - origin            # (B, Tp, 2)
    return {"obs": obs - origin, "pose": pose, "pose_valid": pose_valid, "nb": nb,
            "nb_valid": nb_valid, "gt": gt, "origin": origin[:, 0]}


def rotate_inputs(inp, yaw):
    """Rotate every xy of an inputs dict about the origin by yaw (B,) (training augmentation)."""
    c, s = torch.cos(yaw), torch.sin(yaw)

    def rot(xy):                                                      # (B, ..., 2) by +yaw
        shape = (-1,) + (1,) * (xy.dim() - 2)
        return rotate(xy, c.reshape(shape), s.reshape(shape))

    out = dict(inp)
    for k in ("obs", "nb", "gt"):
        out[k] = rot(inp[k])
    out["pose"] = torch.cat([rot(inp["pose"][..., :2]), inp["pose"][..., 2:]], -1)
    return out


def validity_masks(inp):
    """Token masks (True = left out) from what is absent: traj (B, To), pose (B, To, 24),
    nb (B, M, To)."""
    B, To = inp["obs"].shape[:2]
    return {"traj": torch.zeros(B, To, dtype=torch.bool, device=inp["obs"].device),
            "pose": ~inp["pose_valid"][..., None].expand(B, To, JOINTS),
            "nb": ~inp["nb_valid"]}


def _encoder(d_model, heads, layers, dropout):
    layer = nn.TransformerEncoderLayer(d_model, heads, 4 * d_model, dropout, batch_first=True)
    return nn.TransformerEncoder(layer, layers, enable_nested_tensor=False)


def first_token_plain(encoder, x, mask):
    """The plain computation of first_token: every layer for every token, the first token kept."""
    return encoder(x, src_key_padding_mask=mask)[:, 0]


def attention(attn, q, x, mask):
    """attn(q, x, x, key_padding_mask=mask, need_weights=False)[0] of an nn.MultiheadAttention,
    written out: per head softmax(q_h k_h^T / sqrt(d_h) + mask) v_h, with q_h, k_h, v_h the head's
    slices of attn's input projection of q, x, x, then attn's output projection.
    q (N, Lq, d), x (N, L, d), mask (N, L) True = left out -> (N, Lq, d)."""
    N, Lq, d = q.shape
    L, h = x.shape[1], attn.num_heads
    W, b = attn.in_proj_weight, attn.in_proj_bias                                   # (3d, d), (3d,)
    q = F.linear(q, W[:d], b[:d]).view(N, Lq, h, d // h).transpose(1, 2)            # (N, h, Lq, d_h)
    k, v = F.linear(x, W[d:], b[d:]).view(N, L, 2, h, d // h).permute(2, 0, 3, 1, 4)  # 2 x (N, h, L, d_h)
    s = (q @ k.transpose(-1, -2)) / math.sqrt(d // h)                                 # (N, h, Lq, L)
    p = F.dropout(s.masked_fill(mask[:, None, None], float("-inf")).softmax(-1), attn.dropout, attn.training)
    return attn.out_proj((p @ v).transpose(1, 2).reshape(N, Lq, d))


def encoder_layer(layer, q, x, mask, written_out):
    """A post-norm nn.TransformerEncoderLayer (PyTorch's default) for the queries q (N, Lq, d)
    attending to x (N, L, d), its attention PyTorch's or written out (`attention`):
        h = norm1(q + Attention(q; k, v = x)),  out = norm2(h + W2 relu(W1 h))"""
    a = (attention(layer.self_attn, q, x, mask) if written_out else
         layer.self_attn(q, x, x, key_padding_mask=mask, need_weights=False)[0])
    h = layer.norm1(q + layer.dropout1(a))
    return layer.norm2(h + layer.dropout2(layer.linear2(layer.dropout(layer.activation(layer.linear1(h))))))


def first_token(encoder, x, mask, written_out=None):
    """encoder(x, src_key_padding_mask=mask)[:, 0], computed with the last layer for the first
    token only: x (N, L, d), mask (N, L) True = left out -> (N, d).

    Only the first token's output is used ([CLS] in the CMT, the primary in the social
    transformer), and in the last layer no other token's output reaches it: there the other
    tokens give keys and values only, so their queries, attention output, feed-forward and norms
    are skipped (~1.6x fewer multiply-adds for two layers of 9 tokens).
    written_out (default: on a CPU under torch.autocast, i.e. train_htp.py --precision bf16): every
    layer as `encoder_layer` with `attention`; in bfloat16 on these 9-token sequences that trains
    1.8x faster than PyTorch's fused CPU kernel (1.45x than its math backend; docs/experiments.md
    B6). Otherwise PyTorch's own layers and attention (the numerics every fp32 table was made with).
    Both equal first_token_plain to float rounding, values and gradients (tests/test_htp.py)."""
    assert encoder.norm is None and not encoder.layers[-1].norm_first, "first_token: post-norm layers only"
    if written_out is None:
        written_out = x.device.type == "cpu" and torch.is_autocast_enabled("cpu")
    for layer in encoder.layers[:-1]:
        x = encoder_layer(layer, x, x, mask, written_out=True) if written_out else layer(x, src_key_padding_mask=mask)
    return encoder_layer(encoder.layers[-1], x[:, :1], x, mask, written_out=written_out)[:, 0]


class HTPModel(nn.Module):
    def __init__(self, obs_frames, pred_len, heads=1, d_model=64, layers=2, social_layers=2,
                 attn_heads=4, dropout=0.0, use_pose=True):
        super().__init__()
        self.obs_frames, self.pred_len, self.heads, self.use_pose = obs_frames, pred_len, heads, use_pose
        self.traj_in, self.pose_in = nn.Linear(2, d_model), nn.Linear(4 * JOINTS, d_model)
        emb = lambda *shape: nn.Parameter(0.02 * torch.randn(*shape, d_model))
        self.time_emb, self.mod_emb = emb(obs_frames), emb(2)
        self.cls, self.role_emb = emb(1), emb(2)                   # role: primary, neighbour
        self.cmt = _encoder(d_model, attn_heads, layers, dropout)
        self.social = _encoder(d_model, attn_heads, social_layers, dropout)
        self.head = nn.Sequential(nn.Linear(d_model, 4 * d_model), nn.ReLU(),
                                  nn.Linear(4 * d_model, heads * pred_len * 2))

    def encode(self, traj, traj_mask, pose=None, pose_mask=None):
        """One person per row: traj (N, To, 2), pose (N, To, 24, 3), masks True = left out (traj
        (N, To), pose (N, To, 24)) -> (N, d) [CLS] output."""
        N, To = traj.shape[:2]
        tokens = [self.cls.expand(N, 1, -1), self.traj_in(traj) + self.time_emb + self.mod_emb[0]]
        masks = [torch.zeros(N, 1, dtype=torch.bool, device=traj.device), traj_mask]
        if pose is not None:
            seen = (~pose_mask).to(pose.dtype)[..., None]                                  # (N, To, 24, 1)
            joints = torch.cat([pose * seen, seen], -1).flatten(2)                         # (N, To, 96)
            tokens.append(self.pose_in(joints) + self.time_emb + self.mod_emb[1])
            masks.append(pose_mask.all(-1))
        return first_token(self.cmt, torch.cat(tokens, 1), torch.cat(masks, 1))

    def forward(self, inp, masks=None):
        """inp: make_inputs(...) dict; masks: validity_masks(inp) or training masks ->
        (B, K, Tp, 2) futures relative to the last observed position."""
        masks = validity_masks(inp) if masks is None else masks
        B, M, To = inp["nb"].shape[:3]
        if To != self.obs_frames:
            raise ValueError(f"model sees {self.obs_frames} observed frames, inputs have {To}")
        primary = self.encode(inp["obs"], masks["traj"], *((inp["pose"], masks["pose"]) if self.use_pose else ()))
        present = ~masks["nb"].all(-1)                                    # (B, M)
        nb = primary.new_zeros(B, M, primary.shape[-1])
        if present.any():                                                  # encode only those present
            nb[present] = self.encode(inp["nb"][present], masks["nb"][present])
        people = torch.cat([primary[:, None] + self.role_emb[0], nb + self.role_emb[1]], 1)   # (B, 1 + M, d)
        absent = torch.cat([torch.zeros(B, 1, dtype=torch.bool, device=present.device), ~present], 1)
        out = first_token(self.social, people, absent)
        return self.head(out).view(B, self.heads, self.pred_len, 2)


MODEL_KEYS = ("obs_frames", "pred_len", "heads", "d_model", "layers", "social_layers", "attn_heads",
              "dropout", "use_pose")


def build_model(cfg):
    """An HTPModel from a train_htp.py config (dataclass or the dict saved in a checkpoint)."""
    get = cfg.get if isinstance(cfg, dict) else lambda k: getattr(cfg, k)
    kw = {k: get(k) for k in MODEL_KEYS}
    kw["obs_frames"] = kw["obs_frames"] or get("obs_len")
    return HTPModel(**kw)


def load_htp(path):
    """(model in eval mode, checkpoint dict) of a train_htp.py checkpoint."""
    ck = load_torch(path)
    if not isinstance(ck, dict) or ck.get("kind") != "htp":
        raise DataError(f"{path}: not an HTP checkpoint (made by train_htp.py)")
    model = build_model(ck["config"])
    try:
        model.load_state_dict(ck["model"])
    except (RuntimeError, KeyError) as e:
        raise DataError(f"{path}: HTP weights do not fit its config ({e})") from None
    return model.eval(), ck


def predict(model, w, obs_frames, batch=256):
    """Absolute predictions (W, K, Tp, 2) of windows w (numpy)."""
    out, device = [], next(model.parameters()).device
    with torch.no_grad():
        for idx in np.array_split(np.arange(len(w["obs"])), max(1, len(w["obs"]) // batch)):
            inp = {k: v.to(device) for k, v in make_inputs(w, idx, obs_frames, model.use_pose).items()}
            out.append((model(inp) + inp["origin"][:, None, None]).cpu().numpy())
    return np.concatenate(out)
