# The checks .ci/run makes: `pip install pre-commit && pre-commit install`
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.6.9
    hooks:
      - id: ruff
      - id: ruff-format
  - repo: https://github.com/pre-commit/pre-commit-hooks
    rev: v4.6.0
    hooks:
      - id: check-added-large-files
        args: ["--maxkb=1000"]
        exclude: ^(sb3_sail/data/|experts/)
  - repo: local
    hooks:
      - id: mypy
        name: mypy (the plug-in)
        entry: mypy
        language: system
        pass_filenames: false
        types: [python]
