"""TensorFlow's time for an epoch of ILPO's step 1 at Acrobot's sizes, beside `cargo bench --bench ilpo`.

The dissertation's ILPO code trains step 1 in TensorFlow 1 graph mode, one `session.run` a batch.
This builds the same network and losses in `tf.compat.v1` graph mode: the state embedding
6 -> 128 -> lrelu -> 256, the prior `softmax(FC_|Z|(lrelu(E_p(s))))`, one generator for every
latent (`lrelu(FC_256(one_hot z))` concatenated after `lrelu(E_p(s))` -> FC_256 -> lrelu ->
FC_128 -> lrelu -> FC_6, predicting `s' - s`), `L_min + L_exp` with the generator's predictions
held constant in `L_exp`, Adam (lr 2e-4, beta1 0.5), leaky ReLU slope 0.2, batch 32, |Z| = 3.
It times epochs of 1,563 batches (50,000 transitions) on random Acrobot-shaped states, fed from
NumPy, and prints the median seconds per epoch for each thread count asked for.

With `--demos DIR --export OUT` it instead trains on a dataset directory's episodes (the first
50,000 transitions, as the dissertation's code reads them) and writes every parameter to
`OUT/<our parameter path>.npy`, for `ilpo_fidelity --tf-step1 OUT` to load into the crate's
`LatentPolicyNetwork`; `OUT/check.txt` holds both losses on the first 1,000 transitions, which
the loader recomputes to check the mapping.

TensorFlow is no dependency of the crate; install it outside the repository:

    python3 -m venv /tmp/tf-venv && /tmp/tf-venv/bin/pip install tensorflow-cpu
    /tmp/tf-venv/bin/python benches/peers/ilpo_step1_tf.py --threads 1,2
"""

import argparse
import os
import statistics
import time

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

import numpy as np  # noqa: E402
import tensorflow as tf  # noqa: E402

tf1 = tf.compat.v1
tf1.disable_eager_execution()

STATE_DIM = 6
LATENTS = 3
BATCH = 32
TRANSITIONS = 50_000
NGF = 128
LEAK = 0.2


def dense(x, width, name, bias=True):
    """A fully connected layer with Glorot-uniform weights and zero biases, reused by name."""
    with tf1.variable_scope(name, reuse=tf1.AUTO_REUSE):
        w = tf1.get_variable(
            "weights",
            [int(x.shape[-1]), width],
            initializer=tf1.glorot_uniform_initializer(),
        )
        y = tf.matmul(x, w)
        if bias:
            y += tf1.get_variable("biases", [width], initializer=tf1.zeros_initializer())
        return y


def lrelu(x):
    return tf.maximum(x, LEAK * x)


def step_one_graph():
    """Placeholders for `(s, s')` and the training op of `L_min + L_exp`."""
    states = tf1.placeholder(tf.float32, [None, STATE_DIM])
    next_states = tf1.placeholder(tf.float32, [None, STATE_DIM])
    embedding = dense(lrelu(dense(states, NGF, "encoder_1")), 2 * NGF, "encoder_2")
    flat = lrelu(embedding)
    prior = tf.nn.softmax(dense(flat, LATENTS, "prior"))
    delta = next_states - states
    predictions = []
    for z in range(LATENTS):
        code = lrelu(dense(tf.one_hot([z], LATENTS), 2 * NGF, "action_embedding"))
        code = tf.tile(code, [tf.shape(flat)[0], 1])
        joined = dense(tf.concat([flat, code], axis=-1), 2 * NGF, "state_action_embedding")
        hidden = lrelu(dense(lrelu(joined), NGF, "decoder_1"))
        predictions.append(dense(hidden, STATE_DIM, "decoder_2"))
    expected = sum(tf.stop_gradient(p) * prior[:, z : z + 1] for z, p in enumerate(predictions))
    loss_exp = tf.reduce_mean(tf.reduce_sum(tf.square(delta - expected), axis=1))
    errors = tf.stack([tf.reduce_sum(tf.square(delta - p), axis=1) for p in predictions], -1)
    loss_min = tf.reduce_mean(tf.reduce_min(errors, axis=1))
    train = tf1.train.AdamOptimizer(2e-4, beta1=0.5).minimize(loss_min + loss_exp)
    return states, next_states, train, (loss_min, loss_exp)


def demonstration_pairs(directory, limit=TRANSITIONS):
    """`(s, s')` of the episodes in a dataset directory, in order, at most `limit`."""
    folder = os.path.join(directory, "observations")
    states, next_states = [], []
    for name in sorted(os.listdir(folder)):
        episode = np.load(os.path.join(folder, name)).astype(np.float32)
        states.append(episode[:-1])
        next_states.append(episode[1:])
    return np.concatenate(states)[:limit], np.concatenate(next_states)[:limit]


def our_parameters(session):
    """Each variable under the crate's parameter path; TensorFlow's `[in, out]` kernels are
    burn's `Linear` weights as they are. The first layer on `[lrelu(E_p(s)), c(z)]` is split in
    its state rows (with the bias) and its latent rows (no bias), as the crate computes it."""
    values = {v.op.name: session.run(v) for v in tf1.global_variables() if "Adam" not in v.op.name}
    names = {
        "encoder_1": "embedding.fc1",
        "encoder_2": "embedding.fc2",
        "prior": "prior",
        "action_embedding": "generator.latent_encoder",
        "decoder_1": "generator.fc2",
        "decoder_2": "generator.output",
    }
    out = {}
    for tf_name, ours in names.items():
        out[f"{ours}.weight"] = values[f"{tf_name}/weights"]
        out[f"{ours}.bias"] = values[f"{tf_name}/biases"][None, :]
    joined = values["state_action_embedding/weights"]
    width = joined.shape[0] // 2
    out["generator.fc1_state.weight"] = joined[:width]
    out["generator.fc1_state.bias"] = values["state_action_embedding/biases"][None, :]
    out["generator.fc1_latent.weight"] = joined[width:]
    return out


def export(session, out, check):
    os.makedirs(out, exist_ok=True)
    for name, value in our_parameters(session).items():
        np.save(os.path.join(out, f"{name}.npy"), value.astype(np.float32))
    with open(os.path.join(out, "check.txt"), "w") as f:
        f.write(f"{check[0]} {check[1]}\n")


def train_steps_and_export(demos, out, steps, seed, threads):
    """`steps` batches in the order of one permutation; writes the initial parameters to
    `out/init`, the trained ones to `out`, and the rows of every batch to `out/rows.npy`, so
    that the crate can take the same steps from the same start."""
    tf1.reset_default_graph()
    tf1.set_random_seed(seed)
    states, next_states, train, losses = step_one_graph()
    s, s_next = demonstration_pairs(demos)
    order = np.random.default_rng(seed).permutation(len(s))[: steps * BATCH]
    config = tf1.ConfigProto(
        intra_op_parallelism_threads=threads, inter_op_parallelism_threads=threads
    )
    first = {states: s[:1000], next_states: s_next[:1000]}
    with tf1.Session(config=config) as session:
        session.run(tf1.global_variables_initializer())
        export(session, os.path.join(out, "init"), session.run(losses, first))
        for k in range(steps):
            rows = order[k * BATCH : (k + 1) * BATCH]
            session.run(train, {states: s[rows], next_states: s_next[rows]})
        export(session, out, session.run(losses, first))
    np.save(os.path.join(out, "rows.npy"), order.astype(np.int64))


def train_and_export(demos, out, epochs, seed, threads):
    tf1.reset_default_graph()
    tf1.set_random_seed(seed)
    states, next_states, train, losses = step_one_graph()
    s, s_next = demonstration_pairs(demos)
    rng = np.random.default_rng(seed)
    steps = -(-len(s) // BATCH)
    config = tf1.ConfigProto(
        intra_op_parallelism_threads=threads, inter_op_parallelism_threads=threads
    )
    with tf1.Session(config=config) as session:
        session.run(tf1.global_variables_initializer())
        for epoch in range(epochs):
            order = rng.permutation(len(s))
            began = time.perf_counter()
            for k in range(steps):
                rows = order[k * BATCH : (k + 1) * BATCH]
                session.run(train, {states: s[rows], next_states: s_next[rows]})
            check = session.run(losses, {states: s[:1000], next_states: s_next[:1000]})
            print(f"epoch {epoch + 1}: L_min {check[0]:.5f}, L_exp {check[1]:.5f}, "
                  f"{time.perf_counter() - began:.2f} s")
        export(session, out, check)


def seconds_per_epoch(threads, epochs):
    tf1.reset_default_graph()
    tf1.set_random_seed(0)
    states, next_states, train, _ = step_one_graph()
    rng = np.random.default_rng(0)
    s = rng.normal(0.0, 2.0, (TRANSITIONS, STATE_DIM)).astype(np.float32)
    s_next = (s + rng.normal(0.0, 0.1, s.shape)).astype(np.float32)
    steps = -(-TRANSITIONS // BATCH)
    config = tf1.ConfigProto(
        intra_op_parallelism_threads=threads, inter_op_parallelism_threads=threads
    )
    times = []
    with tf1.Session(config=config) as session:
        session.run(tf1.global_variables_initializer())
        for epoch in range(epochs + 1):
            order = rng.permutation(TRANSITIONS)
            began = time.perf_counter()
            for k in range(steps):
                rows = order[k * BATCH : (k + 1) * BATCH]
                session.run(train, {states: s[rows], next_states: s_next[rows]})
            if epoch > 0:  # the first epoch warms up
                times.append(time.perf_counter() - began)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", default="1,2", help="thread counts, comma-separated")
    parser.add_argument("--epochs", type=int, default=3, help="timed epochs per thread count")
    parser.add_argument("--demos", help="train on this dataset directory instead of timing")
    parser.add_argument("--export", help="where --demos writes the trained parameters")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, help="with --demos: this many batches, not epochs")
    args = parser.parse_args()
    if args.demos and args.steps:
        threads = int(args.threads.split(",")[0])
        train_steps_and_export(args.demos, args.export, args.steps, args.seed, threads)
        return
    if args.demos:
        threads = int(args.threads.split(",")[0])
        train_and_export(args.demos, args.export, args.epochs, args.seed, threads)
        return
    print(f"TensorFlow {tf.__version__}, ILPO step 1, Acrobot sizes, batch {BATCH}")
    for threads in [int(t) for t in args.threads.split(",")]:
        seconds = seconds_per_epoch(threads, args.epochs)
        print(f"threads {threads}: {seconds:.2f} s per epoch of {-(-TRANSITIONS // BATCH)} steps")


if __name__ == "__main__":
    main()
