# The gates of scripts/test-all as pre-commit hooks (local: no hook repositories
# to fetch; Python tools pinned as in pyproject's [test] extra).
# Install with `pip install pre-commit && pre-commit install`.
repos:
  - repo: local
    hooks:
      - id: cargo-fmt
        name: cargo fmt --check
        entry: cargo fmt --all -- --check
        language: system
        types: [rust]
        pass_filenames: false
      - id: cargo-clippy
        name: cargo clippy (warnings are errors)
        entry: cargo clippy --workspace --all-targets --profile ci -- -D warnings
        language: system
        types: [rust]
        pass_filenames: false
      - id: ruff-check
        name: ruff check
        entry: ruff check python tests scripts
        language: python
        additional_dependencies: ["ruff==0.17.7"]
        types: [python]
        pass_filenames: false
      - id: ruff-format
        name: ruff format --check
        entry: ruff format --check python tests scripts
        language: python
        additional_dependencies: ["ruff==0.17.7"]
        types: [python]
        pass_filenames: false
      - id: mypy
        name: mypy
        entry: python3 -m mypy
        language: system
        types_or: [python, pyi]
        pass_filenames: false
      - id: stubtest
        name: stubtest (_core.pyi against the installed extension)
        entry: python3 -m mypy.stubtest wedgecontact._core --allowlist scripts/stubtest-allowlist.txt
        language: system
        files: ^(python/wedgecontact/_core\.pyi|crates/py/)
        pass_filenames: false
