Z
sample1
sample2