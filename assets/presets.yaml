# agrl train's presets: every option's value, per robot kind (point or arm)
# and with or without demonstrations. A preset's sections apply in this
# order, each overriding the ones before: all, then point or arm, then demos
# or no_demos, then e.g. arm_no_demos. `agrl train --show-preset NAME`
# prints the result with each option's meaning; --steps, --num-demos and
# --config override it.

# The default. An update per env step collected (the paper: 10 per 5
# episodes, i.e. 0.02), with TD3's twin critics, target smoothing and
# delayed actor updates, a Q-normalised actor loss (TD3+BC), uniform
# replay, faster targets and critic, and more exploration; each measured on
# the point world, task 1.
fast:
  all:
    total_steps: 150000
    scale_steps_with_visits: true
    episodes_per_cycle: 5
    updates_per_cycle: 0
    updates_per_step: 1
    batch_interaction: 32
    batch_demo: 32
    exploration_noise: 0.4
    curriculum: true
    eval_every: 10000
    eval_episodes: 10
    bc_updates: 3000
    replay_capacity: 1000000
    prioritized: false
    per_alpha: 0.6
    per_beta_start: 0.4
    n_step: 1
    warmup_steps: 1000
    warmup_noise: 1
    noise_theta: 1
    crm: false
    relabel: 0
    normalize_obs: false
    actor_lr: 0.0003
    critic_lr: 0.001
    lr_end: 1
    schedule_steps: 0      # 0: total_steps
    gamma: 0.99
    tau: 0.02
    bc_lambda_start: 0.8
    bc_lambda_end: 0.1
    bc_decay_updates: 30000
    critic_warmup: 1000
    normalize_q: true
    q_filter: false
    action_l2: 0
    twin_critics: true
    target_noise: 0.2
    target_noise_clip: 0.5
    policy_delay: 2
    rho_max: 1
    success_bonus: 20
    failure_penalty: 20
    absorbing: false
    progress_bonus: 0
    num_demos: 50
    few_demos_below: 50
    demo_speed: 0.5
    demo_gain: 8
    demo_lift: 0.12
    demo_min_speed: 0
    demo_order: fixed
  point:
    total_steps: 30000   # half a minute on the point world
    eval_every: 5000
  # Without demonstrations nothing shows the way: counterfactual experience
  # (every step replayed in every automaton state), correlated exploration
  # that moves the robot, random actions before the first update, no critic
  # warm-up, observations normalised. Point world, task 1, seed 0, final
  # success of the 10-trial evaluations (150k steps): these settings reach
  # 90 % at 60k steps and hold 100 % from 80k; without CRM 70 % at 150k;
  # independent Gaussian noise instead of OU 90 % at 60k but not held;
  # without normalisation 90 % at 70k, not held; 1-step returns 90 % at 90k.
  no_demos:
    crm: true
    noise_theta: 0.15      # correlated over about 7 steps (0.35 s at 20 Hz)
    exploration_noise: 0.3
    target_noise: 0.2      # no larger than the behaviour noise
    critic_warmup: 0
    normalize_obs: true
    warmup_steps: 5000
    n_step: 3
    progress_bonus: 2
  point_no_demos:
    total_steps: 100000
    eval_every: 5000
  # Measured on the arm, task 1 (seed 0; success of 10 evaluation episodes):
  # with the point world's settings RL undid behaviour cloning (60 % -> 0-10 %
  # by 40k steps: exploration at 0.4 rad/s per joint hits the table, and the
  # actor followed an untrained critic). A 10k-update critic warm-up, less
  # noise, the cloning weight held at 0.8, 5-step returns and 200
  # demonstrations (cloning alone: 20 % with 50, 60 % with 200) reach 100 %
  # from 120k steps on.
  #
  # Past the demonstrator (held out: 100 scenes of --eval-seed 0 per run,
  # training seeds 3 and 4, never tuned on; success, steps over successes):
  # those values (exploration 0.1, the weight held at 0.8, 5-step returns)
  # gave task 1 95 / 98 % in 32.6 / 31.7 steps, task 2 97 % in 34.1 (seed
  # 3), the demonstrator's own pace. A Q-filter (cloning only where the
  # critic rates the demonstration's action above the policy's): task 1
  # 96 / 99 % in 29.4 / 29.2, task 2 100 % in 30.6; with it, exploration
  # 0.2: 94 % in 28.6; the weight at 0.4: 96 % in 29.2; both: 98 / 90 %
  # in 28.6 / 28.8, task 2 94 % in 29.2; both and 3-step returns: task 1
  # 99 / 99 % in 27.9 / 28.5, task 2 99 % in 29.0 (these values); 2-step
  # 93 %, 1-step 99 % in 28.0; the discount 0.98: 99 % in 28.5. Without
  # the filter, the weight decayed to 0 over 100k updates: 93 % in 31.1
  # (with the filter 89 %); to 0.2: 88 %; the weight at 0.2: 91 %;
  # exploration 0.3: 92 %; 2 updates per env step: 97 % in 29.8 (task 1,
  # seed 3 each).
  arm:
    total_steps: 150000
    critic_warmup: 10000
    bc_updates: 10000
    num_demos: 200
    # Arm, 150k steps, final policies over 50 trials (seed 1): demo_speed
    # 0.5 m/s: task 1 98 % in 39.0 steps, task 2 96 % in 41.6; 0.8: 98 % in
    # 33.6, 98 % in 35.1; 0.9: 96 % in 32.7, 100 % in 33.4; 1.0: 94 % in
    # 32.9, 100 % in 33.7 (the joints' limits then bound the pace).
    demo_speed: 0.9
    # 0 (slowing to rest at the aim point): task 1 100 / 96 % in 34.1 / 32.7
    # steps (seeds 0 / 1), the failures stalled at a region's boundary; 0.3:
    # 100 / 98 % in 32.5 / 32.4; 0.45: 96 / 92 %.
    demo_min_speed: 0.3
    # Seeds 0-2, 50 trials, steps with a failure as 100, without
    # counterfactual experience: demo_gain 8 (slowing within 11 cm of the
    # aim point): task 1 100, 98, 100 % (33.6), task 2 100, 96, 96 %
    # (34.9); 11 (within 8 cm): 100, 98, 100 % (31.6), 94, 98, 100 %
    # (33.8); 16: task 1 80, 80 % (seeds 0, 1), task 2 96, 100, 96 %
    # (33.7). With counterfactual experience and 11: task 1 98, 100, 100 %
    # (32.7), task 2 100, 100, 98 % (32.8); with it and 8: 98 % (34.9) and
    # 99 % (34.0) over the 3 seeds. These values.
    demo_gain: 11
    crm: true
  # With demonstrations (the values of the comment above the arm's).
  arm_demos:
    exploration_noise: 0.2
    q_filter: true
    bc_lambda_start: 0.4
    bc_lambda_end: 0.4
    n_step: 3
  # The arm without demonstrations, task 1, seed 0 (10-trial evaluations):
  # without the progress bonus the policy hovers a few cm above the first
  # disk (0 % at 300k steps, as with 256-sample batches, or exploration 0.2
  # and target smoothing 0.1); with a bonus of 2 per automaton step it
  # reaches 80 % at 475k and 1.0 first at 550k, then 40-100 %; a bonus of 5:
  # 60-70 %. Its failures hover 1-2 cm outside a disk, above the table:
  # with a table penalty of 5 instead of 20 the first 100 % comes at 325k.
  # Task 2 (bonus 2, penalty 20): 90-100 % from 500k.
  # With these, 600k steps gave 90 %, 64 % and 80 % (task 1, seeds 0-2; 50
  # trials). The failures stall 2-3 cm above the table, 3-7 cm beside the
  # first disk, with the shoulder and elbow still: target smoothing of 0.2
  # makes the twin critics' minimum wary of any move near the table. Task 1,
  # final policies over 50 trials: target_noise 0.1 gives 90 % (seed 1) and
  # 72 % (seed 2); 0.05 82 % (seed 1); one critic instead of two 34 % (seed
  # 2); prioritized replay 76 % (seed 1); lr_end 0.1 76 % (seed 1); 128-row
  # batches 90 % (seed 2, 10.5 minutes); a progress bonus of 10 with the table at
  # 20, 82 % (seed 2). Two updates per env step with target_noise 0.1: 98 %
  # (seed 2), in 8 minutes on one core. Over 3 seeds and both tasks it did
  # not hold: task 1 84, 48, 98 %, task 2 84, 86, 64 % (seeds 0-2), against
  # 600k steps at constant rates' 90, 64, 80 % and 92, 86, 86 %, at 1.7
  # times the time.
  # Those policies were still moving: their 10-trial evaluations swung
  # between 50 % and 100 % from one to the next. The paper's 1M steps at
  # constant rates: 96, 72, 78 % and 100, 98, 98 %; a table penalty of 2
  # at 600k: 74, 96, 84 % (task 1). 1M steps with the learning rates
  # decaying linearly to a tenth: 92, 98, 92 % and 98, 92, 100 %, 8-10
  # minutes a run (two at a time); these values.
  arm_no_demos:
    total_steps: 1000000   # 8-10 minutes on one core
    lr_end: 0.1
    warmup_steps: 10000
    eval_every: 25000
    failure_penalty: 5
  # Few demonstrations (a person's ten, from agrl teleop): with the arm's
  # settings above, made for 200 generated ones, 10 key-log demonstrations
  # of task 1 (examples/teleop/task1_arm.keys, 103-185 steps each) give 0 %
  # at 150k steps and 30 % at 600k (seed 0; 10 generated ones: 10-20 %;
  # both before those settings had counterfactual experience and
  # demo_gain 11).
  # The exploration of the runs without demonstrations, with the cloning
  # weight decaying from 0.8 to 0.1 over 100k updates: 90 % at 300k.
  arm_few_demos:
    total_steps: 600000
    eval_every: 25000
    q_filter: false         # as measured, before the arm's Q-filter
    bc_lambda_start: 0.8
    crm: true
    noise_theta: 0.15
    exploration_noise: 0.3
    target_noise: 0.2
    critic_warmup: 0
    normalize_obs: true
    warmup_steps: 10000
    n_step: 3
    progress_bonus: 2
    failure_penalty: 5
    bc_lambda_end: 0.1
    bc_decay_updates: 100000

# The paper's loop: 5 episodes, then 10 updates; DDPG; prioritized replay;
# the cloning weight from 0.8 to 0.1 over 30k updates; 1M env steps.
paper:
  all:
    total_steps: 1000000
    scale_steps_with_visits: false
    episodes_per_cycle: 5
    updates_per_cycle: 10
    updates_per_step: 0
    batch_interaction: 32
    batch_demo: 32
    exploration_noise: 0.2
    curriculum: true
    eval_every: 25000
    eval_episodes: 10
    bc_updates: 2000
    replay_capacity: 1000000
    prioritized: true
    per_alpha: 0.6
    per_beta_start: 0.4
    n_step: 1
    warmup_steps: 1000
    warmup_noise: 1
    noise_theta: 1
    crm: false
    relabel: 0
    normalize_obs: false
    actor_lr: 0.0003
    critic_lr: 0.0003
    lr_end: 1
    schedule_steps: 0      # 0: total_steps
    gamma: 0.99
    tau: 0.005
    bc_lambda_start: 0.8
    bc_lambda_end: 0.1
    bc_decay_updates: 30000
    critic_warmup: 1000
    normalize_q: false
    q_filter: false
    action_l2: 0
    twin_critics: false
    target_noise: 0.2
    target_noise_clip: 0.5
    policy_delay: 1
    rho_max: 1
    success_bonus: 20
    failure_penalty: 20
    absorbing: false
    progress_bonus: 0
    num_demos: 50
    demo_speed: 0.5
    demo_gain: 8
    demo_lift: 0.12
    demo_min_speed: 0
    demo_order: fixed
  arm:
    demo_speed: 0.9
    demo_min_speed: 0.3
  # The arm with demonstrations, the paper's algorithm kept (one critic,
  # prioritized replay, the demonstration buffer, cloning first, then a
  # decaying cloning weight): with the values above every method ends at
  # 0 % in 1M steps (20k updates, fewer than the weight's schedule). With
  # one update per env step, a Q-normalised actor loss, 200 demonstrations,
  # 10k cloning steps and critic-only updates, and the exploration and
  # reward of the runs without demonstrations (counterfactual experience,
  # OU noise of 0.3, normalised observations, 3-step returns, a bonus of 2
  # per automaton step, a table penalty of 5), the weight decaying over
  # 300k updates: task 1 92 % at 1M steps, task 2 90 % after cloning, then
  # 20-60 % (seed 0, 10-trial evaluations); the weight ending at 0.4, policy
  # updates every 2nd step, an actor learning rate of 1e-4, no
  # counterfactual experience, tau 0.001 or target smoothing (0.1, 0.2) on
  # the one critic (a build that applied it): all 20-80 % from 100k to 400k
  # steps (task 2, seed 0).
  # The fast preset's arm settings instead (Gaussian exploration of 0.1,
  # 5-step returns, the table at -20, tau 0.02, critic lr 1e-3, 150k steps;
  # task 2, seed 0, 50 trials): one critic 98 %; with prioritized replay 92
  # % (task 1 92 %); the weight from 0.8 to 0.1 over the paper's 30k
  # updates 74 %, over 300k 98 %; to 0.4 over 150k (the run's length) 100
  # %. That over 3 seeds: task 1 100, 92, 96 %, task 2 100, 96, 92 %; with
  # the paper preset's tau 0.005 and critic lr 3e-4 96, 88, 94 % and 78,
  # 96, 96 %. These values.
  arm_demos:
    total_steps: 150000
    eval_every: 10000
    updates_per_cycle: 0
    updates_per_step: 1
    normalize_q: true
    num_demos: 200
    bc_updates: 10000
    critic_warmup: 10000
    bc_lambda_end: 0.4
    bc_decay_updates: 150000
    exploration_noise: 0.1
    n_step: 5
    tau: 0.02
    critic_lr: 0.001
