"""Input coders: recode an observation as a feature vector for linear learners."""
