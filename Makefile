# Convenience targets; each is one of the documented scripts.
.PHONY: docs test main

docs:  ## build the Sphinx site into docs/_build/html (warnings are errors)
	scripts/docs

test:  ## lint and run the test suite, doctests of the docs included
	scripts/test

main:  ## regenerate proofs, Table 1, figures and the example plan
	scripts/main
