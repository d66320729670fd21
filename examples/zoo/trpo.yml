# SAIL-b with rl-baselines3-zoo, TRPO with the paper's settings (OpenAI baselines' TRPO:
# 1,024 steps per iteration, 2 x 100 tanh networks), trained on the learned reward:
#
#   python -m rl_zoo3.train --algo trpo --env Hopper-v4 -conf examples/zoo/trpo.yml
#
# VecSAILWrapper sits below VecNormalize, which normalises observations only (a normalised
# reward would make the wrapper reward step by step). SAILCallback finds the wrapper in the
# model's environment. The zoo's evaluations report the environment's own return (its Monitor
# sits below the wrapper), and so does `enjoy`: a wrapper that no SAILCallback trains serves the
# environment's reward (`outside_training: env`; enjoy's copy has an untrained reward model).
# The callback applies sb3-sail's recipe, as `sb3-sail train` does: a cloned start, a fading pull
# back to it, and the policy's sampled actions for the reward (`sb3_sail.Recipe`; the callback's
# clone_steps: 0 and pull_steps: 0, the wrapper's sampled_actions: false turn them off). The
# shipped demonstrations are used whole (the runner takes 4 trajectories, every 20th pair).
Hopper-v4: &sail-b-trpo
  n_timesteps: !!float 3e6
  policy: MlpPolicy
  n_envs: 8
  n_steps: 128
  target_kl: 0.01
  cg_max_steps: 10
  cg_damping: 0.1
  gae_lambda: 0.97
  n_critic_updates: 5
  learning_rate: !!float 1e-3
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  policy_kwargs: "dict(net_arch=dict(pi=[100, 100], vf=[100, 100]), activation_fn=nn.Tanh)"
  vec_env_wrapper:
    - sb3_sail.VecSAILWrapper:
        expert_demos: "shipped:Hopper-v4"
        method: sail-b
        outside_training: env
  callback:
    - sb3_sail.SAILCallback
HalfCheetah-v4:
  <<: *sail-b-trpo
  n_timesteps: !!float 3e6
  vec_env_wrapper:
    - sb3_sail.VecSAILWrapper:
        expert_demos: "shipped:HalfCheetah-v4"
        method: sail-b
        outside_training: env
Walker2d-v4:
  <<: *sail-b-trpo
  n_timesteps: !!float 3e6
  vec_env_wrapper:
    - sb3_sail.VecSAILWrapper:
        expert_demos: "shipped:Walker2d-v4"
        method: sail-b
        outside_training: env
Reacher-v4:
  <<: *sail-b-trpo
  n_timesteps: !!float 1e6
  vec_env_wrapper:
    - sb3_sail.VecSAILWrapper:
        expert_demos: "shipped:Reacher-v4"
        method: sail-b
        outside_training: env
Ant-v4:
  <<: *sail-b-trpo
  n_timesteps: !!float 5e6
  vec_env_wrapper:
    - sb3_sail.VecSAILWrapper:
        expert_demos: "shipped:Ant-v4"
        method: sail-b
        outside_training: env
        disc_kwargs: {learning_rate: !!float 1e-4}
Humanoid-v4:
  <<: *sail-b-trpo
  n_timesteps: !!float 3e7
  vec_env_wrapper:
    - sb3_sail.VecSAILWrapper:
        expert_demos: "shipped:Humanoid-v4"
        method: sail-b
        outside_training: env
        disc_kwargs: {learning_rate: !!float 1e-4}
  callback:
    - sb3_sail.SAILCallback:
        train_freq: 5
