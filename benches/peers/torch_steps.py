"""PyTorch's time for the training steps of `cargo bench --bench conv`, for scale.

The same networks (same shapes, layers and batch of 32), the same losses and Adam, on the CPU
with 2 threads: the Nature CNN on 84x84x3 pictures, the platformer's image ILPO step-1 network
(64x64, |Z| = 5), appendix A.3's value network at full width on 25x25 mazes and appendix A.2's
twin towers on 45x45 pictures. Prints the median of 30 steps after 5 of warm-up, in ms.

PyTorch is no dependency of the crate; install it outside the repository:

    python3 -m venv /tmp/torch-venv && /tmp/torch-venv/bin/pip install torch
    /tmp/torch-venv/bin/python benches/peers/torch_steps.py
"""

import statistics
import time

import torch
import torch.nn.functional as F
from torch import nn

BATCH = 32
WARM_UP = 5
STEPS = 30


def nature_cnn(actions=6):
    """Conv 32 8x8/4 -> Conv 64 4x4/2 -> Conv 64 3x3/1 -> FC 512 -> FC |A|, ReLU between."""
    return nn.Sequential(
        nn.Conv2d(3, 32, 8, stride=4), nn.ReLU(),
        nn.Conv2d(32, 64, 4, stride=2), nn.ReLU(),
        nn.Conv2d(64, 64, 3, stride=1), nn.ReLU(),
        nn.Flatten(), nn.Linear(64 * 7 * 7, 512), nn.ReLU(),
        nn.Linear(512, actions),
    )


def nature_cnn_step():
    net = nature_cnn()
    images = torch.rand(BATCH, 3, 84, 84)
    targets = torch.rand(BATCH, 6)
    return net, lambda: ((net(images) - targets) ** 2).mean()


class IlpoImageNetwork(nn.Module):
    """models/src/imitation/latent_policy.rs with image_generator.rs and
    models/src/observations/conv_encoder.rs: six 4x4 stride-2 convolutions (30, 60, 120, 120,
    120, 120 channels), a 120-wide latent code, six 4x4 stride-2 transposed convolutions with
    U-Net skips, run once per (state, latent)."""

    def __init__(self, latents=5, side=64, widths=(30, 60, 120, 120, 120, 120), code=120):
        super().__init__()
        self.latents, self.side = latents, side
        inputs = [3] + list(widths[:-1])
        self.convs = nn.ModuleList(
            nn.Conv2d(i, o, 4, stride=2, padding=1) for i, o in zip(inputs, widths)
        )
        layers = len(widths)
        outputs = [3 if layers - 1 - k == 0 else widths[layers - 2 - k] for k in range(layers)]
        deconv_inputs = [widths[-1] + code] + [
            outputs[k - 1] + widths[layers - 1 - k] for k in range(1, layers)
        ]
        self.deconvs = nn.ModuleList(
            nn.ConvTranspose2d(i, o, 4, stride=2, padding=1)
            for i, o in zip(deconv_inputs, outputs)
        )
        self.latent_encoder = nn.Linear(latents, code)
        self.prior = nn.Linear(widths[-1], latents)

    def forward(self, states):
        batch, z = states.shape[0], self.latents
        x = states.reshape(batch, 3, self.side, self.side)
        maps = []
        for i, conv in enumerate(self.convs):
            x = conv(x)
            maps.append(F.leaky_relu(x, 0.2) if i < len(self.convs) - 1 else x)
        last = maps.pop()
        bottleneck = F.leaky_relu(last, 0.2)
        codes = F.leaky_relu(self.latent_encoder(torch.eye(z)), 0.2)
        _, _, h, w = bottleneck.shape
        codes = codes.reshape(1, z, -1, 1, 1).expand(batch, z, -1, h, w).reshape(batch * z, -1, h, w)

        def per_latent(m):
            return m.unsqueeze(1).expand(-1, z, -1, -1, -1).reshape(batch * z, *m.shape[1:])

        x = self.deconvs[0](torch.cat([per_latent(bottleneck), codes], 1))
        for layer in self.deconvs[1:]:
            x = layer(F.leaky_relu(torch.cat([x, per_latent(maps.pop())], 1), 0.2))
        deltas = x.reshape(batch, z, -1)
        return deltas, self.prior(F.leaky_relu(last.flatten(1), 0.2))

    def losses(self, states, next_states):
        deltas, logits = self(states)
        delta = (next_states - states).unsqueeze(1)
        errors = ((delta - deltas) ** 2).sum(2)
        minimum = errors.min(1).values.mean()
        probs = torch.softmax(logits, 1).unsqueeze(2)
        expected = (probs * deltas.detach()).sum(1, keepdim=True)
        expectation = ((delta - expected) ** 2).sum(2).mean()
        return minimum + expectation


def ilpo_step():
    net = IlpoImageNetwork()
    states = torch.rand(BATCH, 3 * 64 * 64)
    next_states = states + 0.1
    return net, lambda: net.losses(states, next_states)


def same_padding(kernel, stride, size):
    """burn's `Same`: ceil(size / stride) outputs, the odd pixel of padding after."""
    needed = (max(-(-size // stride), 1) - 1) * stride + kernel
    total = max(needed - size, 0)
    return total // 2, total - total // 2


class ValueNetwork(nn.Module):
    """Appendix A.3 at full width: five stride-2 `Same` convolutions (64, 128, 256, 256, 256
    filters, kernels 16, 8, 4, 2, 1 raised to the stride and capped at the map), three FC 32
    and FC 1, leaky ReLU 0.2 after every layer but the last."""

    def __init__(self, side=25, filters=(64, 128, 256, 256, 256), kernels=(16, 8, 4, 2, 1)):
        super().__init__()
        self.convs, self.pads = nn.ModuleList(), []
        channels = 3
        for f, k in zip(filters, kernels):
            k = min(max(k, 2), side)
            self.convs.append(nn.Conv2d(channels, f, k, stride=2))
            before, after = same_padding(k, 2, side)
            self.pads.append((before, after, before, after))
            channels, side = f, -(-side // 2)
        flat = channels * side * side
        self.hidden = nn.ModuleList([nn.Linear(flat, 32), nn.Linear(32, 32), nn.Linear(32, 32)])
        self.output = nn.Linear(32, 1)

    def forward(self, x):
        for conv, pad in zip(self.convs, self.pads):
            x = F.leaky_relu(conv(F.pad(x, pad)), 0.2)
        x = x.flatten(1)
        for layer in self.hidden:
            x = F.leaky_relu(layer(x), 0.2)
        return self.output(x).flatten()


def value_step():
    net = ValueNetwork()
    images = torch.rand(BATCH, 3, 25, 25)
    targets = torch.ones(BATCH)
    return net, lambda: ((net(images) - targets) ** 2).mean()


def tower(side=45):
    """Appendix A.2: Conv 64 11x11/4 -> BN -> ELU -> maxpool 3/2 -> Conv 192 5x5/2 -> BN ->
    ELU -> maxpool -> FC 400 -> BN -> ELU -> FC 100, every convolution and pool padded by half
    its kernel."""
    conv1 = (side + 10 - 11) // 4 + 1
    pool1 = (conv1 + 2 - 3) // 2 + 1
    conv2 = (pool1 + 4 - 5) // 2 + 1
    pool2 = (conv2 + 2 - 3) // 2 + 1
    return nn.Sequential(
        nn.Conv2d(3, 64, 11, stride=4, padding=5), nn.BatchNorm2d(64), nn.ELU(),
        nn.MaxPool2d(3, stride=2, padding=1),
        nn.Conv2d(64, 192, 5, stride=2, padding=2), nn.BatchNorm2d(192), nn.ELU(),
        nn.MaxPool2d(3, stride=2, padding=1),
        nn.Flatten(), nn.Linear(192 * pool2 * pool2, 400), nn.BatchNorm1d(400), nn.ELU(),
        nn.Linear(400, 100),
    )


def towers_step():
    state_tower, goal_tower = tower(), tower()
    net = nn.ModuleList([state_tower, goal_tower])
    states_i, goals_i, states_j, goals_j = (torch.rand(BATCH, 3, 45, 45) for _ in range(4))

    def loss():
        states = state_tower(torch.cat([states_i, states_j]))
        goals = goal_tower(torch.cat([goals_i, goals_j]))
        state_i, state_j = states[:BATCH], states[BATCH:]
        goal_i, goal_j = goals[:BATCH], goals[BATCH:]
        matching = (state_i * goal_i).sum(1)
        other_state = (state_j * goal_i).sum(1)
        other_goal = (state_i * goal_j).sum(1)
        return (F.relu(other_state - matching + 1) + F.relu(other_goal - matching + 1)).mean()

    return net, loss


def median_step_ms(build):
    net, loss = build()
    optim = torch.optim.Adam(net.parameters(), lr=1e-4)
    times = []
    for step in range(WARM_UP + STEPS):
        started = time.perf_counter()
        optim.zero_grad()
        loss().backward()
        optim.step()
        if step >= WARM_UP:
            times.append(time.perf_counter() - started)
    return 1000 * statistics.median(times)


def main():
    torch.set_num_threads(2)
    torch.manual_seed(0)
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads, median of {STEPS} steps")
    for name, build in [
        ("nature_cnn_84x84x3_batch32", nature_cnn_step),
        ("ilpo_image_64x64_z5_batch32", ilpo_step),
        ("a3_value_full_width_25x25_batch32", value_step),
        ("a2_towers_45x45_batch32", towers_step),
    ]:
        print(f"{name}: {median_step_ms(build):.1f} ms")


if __name__ == "__main__":
    main()
