j	
sample1